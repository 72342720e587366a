"""`pipeclog ...`: the command line (cli.main), and the entries the Snakemake rules call."""

from pipeclog.cli.commands import main

__all__ = ["main"]
