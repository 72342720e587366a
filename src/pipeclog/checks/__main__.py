"""``python -m pipeclog.checks --sweeps results/sweeps --out paper_checks [--strict]``."""

import sys

from .report import main

if __name__ == "__main__":
    sys.exit(main())
