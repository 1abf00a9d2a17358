"""The paper against ctdem: the reference page of each report of the paper study, as Markdown.

Reads ``tables/reference.csv`` of each report folder given (``results/paper/<series>/`` of
``snakemake --configfile config/paper.yaml``, or a ``ctdem report`` of some of a series'
runs) and prints one Markdown table: the quantity, the diameter (or the two of a drop), the
paper's value, ctdem's mean and 95 % CI over the valid replicates (n), their ratio and
whether they agree within 15 %.

    python benchmarks/paper_comparison.py results/paper/ct results/paper/random ...
"""

import argparse
import math
import sys
from pathlib import Path

import pandas as pd


def _fmt(value):
    return "" if not math.isfinite(value) else f"{value:.4g}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("reports", nargs="+", type=Path)
    args = parser.parse_args(argv)
    print("| series | quantity | D (mm) | paper | ctdem mean | 95 % CI | n | ctdem / paper "
          "| within 15 % |")
    print("|---|---|---|---|---|---|---|---|---|")
    for folder in args.reports:
        table = pd.read_csv(folder / "tables" / "reference.csv")
        for row in table.itertuples(index=False):
            diameters = (f"{row.D_mm:g}" if not math.isfinite(row.D_to_mm)
                         else f"{row.D_mm:g} -> {row.D_to_mm:g}")
            interval = ("" if not math.isfinite(row.ci_low)
                        else f"{_fmt(row.ci_low)} to {_fmt(row.ci_high)}")
            print(f"| {folder.name} | {row.quantity} ({row.unit}) | {diameters} | "
                  f"{row.reference:g} | {_fmt(row.mean)} | {interval} | {row.n} | "
                  f"{_fmt(row.ratio)} | {'yes' if row.agrees else 'no'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
