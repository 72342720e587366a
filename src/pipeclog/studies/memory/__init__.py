"""Is clogging memoryless? The avalanches of the campaign's trials as survival times."""
