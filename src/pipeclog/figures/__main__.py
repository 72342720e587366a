"""``python -m pipeclog.figures ID --inputs DATASET... --out PATH...``: draw one figure."""

from __future__ import annotations

import argparse
import sys

from pipeclog.figures import FIGURES, SWEEP_FIGURE, render


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pipeclog.figures", description=__doc__)
    ap.add_argument("figure", choices=sorted([*FIGURES, SWEEP_FIGURE.id]), metavar="ID",
                    help="figure id (fig2a, ...; 'sweep': J(D/d) of any one sweep dataset)")
    ap.add_argument("--inputs", nargs="+", required=True, help="datasets, in the figure's order")
    ap.add_argument("--out", nargs="+", required=True, help="output files (.png, .pdf, .gif)")
    args = ap.parse_args(argv)
    paths = render(args.figure, args.inputs, args.out)
    for p in paths:
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
