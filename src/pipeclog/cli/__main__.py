"""``python -m pipeclog.cli COMMAND ...``: the same as ``pipeclog COMMAND ...`` (what the
Snakemake rules call, in whichever environment runs them)."""

import sys

from pipeclog.cli.commands import main

sys.exit(main())
