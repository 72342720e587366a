"""``python -m pipeclog.checks --sweeps results/default/sweeps --out DIR [--strict]``."""

import sys

from pipeclog.checks.report import main

if __name__ == "__main__":
    sys.exit(main())
