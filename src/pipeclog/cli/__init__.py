"""`pipeclog ...`: the command line (cli.commands dispatches to cli.workflow, cli.campaign,
cli.outputs and cli.studies), and the entries the Snakemake rules call."""

from pipeclog.cli.commands import main

__all__ = ["main"]
