"""The tables of docs/partial.md from a run of config/benchmarks/partial.yaml.

    PCGAU_PARTIAL=/your/folder snakemake -c2 --configfile config/benchmarks/partial.yaml
    python benchmarks/partial.py results/runs/partial/tables/pairs.csv
    python benchmarks/partial.py results/runs/partial      # the pair metrics, before the tables job

Splits each dataset's pairs into its two cases by the source's name (a part's name holds ``-``:
``tr_reg_080-cut``): partial-to-full (source whole, target a part of another shape) and
partial-to-partial; prints per case and method the AGE of PC-GAU and LB (x1e-3, on the source
at the whole's unit area): mean, median and worst pair, the mean relative error of PC-GAU
against LB, the pairs where PC-GAU is better, and the mean coverage.

    python benchmarks/partial.py results/runs/on/tables/pairs.csv --against results/runs/off/tables/pairs.csv

compares two runs of one method instead (``--method``, default partial; the indicator on and off):
per dataset, case and basis the mean, median and worst AGE of each, and the pairs where the first
is lower.
"""

import argparse
import csv
import glob
import os
import statistics
from collections import defaultdict

BASES = ("pcgau", "lb")
METHODS = ("gt", "no17", "zoomout", "partial")


def records(path):
    """The pair rows of ``pairs.csv``, or of the pair-metric artifacts under a run's folder."""
    if path.endswith(".csv"):
        with open(path) as fh:
            return [r for r in csv.DictReader(fh) if r["age"]]
    from pcgau.io.store import read_artifact

    found = glob.glob(os.path.join(path, "*", "metrics", "pairs", "*", "*.h5"))
    return [read_artifact(p)[1] for p in sorted(found)]


def read(path):
    """``{(dataset, case, method): {basis: {(source, target): (age, coverage)}}}``."""
    out = defaultdict(lambda: defaultdict(dict))
    for r in records(path):
        case = "partial-to-partial" if "-" in r["source"] else "partial-to-full"
        cov = float(r["coverage"]) if r.get("coverage") not in (None, "") else 1.0
        out[(r["dataset"], case, r["method"])][r["basis"]][(r["source"], r["target"])] = (float(r["age"]), cov)
    return out


def row(method, per):
    """One Markdown row: the pairs both bases matched."""
    pairs = sorted(set(per["pcgau"]) & set(per["lb"]))
    age = {b: [per[b][p][0] * 1e3 for p in pairs] for b in BASES}
    re = [(a - b) / b for a, b in zip(age["pcgau"], age["lb"]) if b > 0]
    stats = [f"{f(age[b]):.1f}" for f in (statistics.mean, statistics.median, max) for b in BASES]
    better = sum(a < b for a, b in zip(age["pcgau"], age["lb"]))
    cov = statistics.mean(per["lb"][p][1] for p in pairs)
    return (
        f"| {method} | {len(pairs)} | {cov:.2f} | "
        + " | ".join(stats)
        + f" | {100 * statistics.mean(re):+.1f}% | {better} |"
    )


def compare(new, old, method):
    """Markdown rows of run ``new`` against run ``old`` (each :func:`read`) for ``method``."""
    out = [
        "| dataset | case | basis | pairs | mean | mean before | median | median before | worst | worst before "
        "| lower |\n|---|---|---|---|---|---|---|---|---|---|---|"
    ]
    for dataset, case in sorted({k[:2] for k in new if k[2] == method}):
        for b in BASES:
            a, o = new[(dataset, case, method)][b], old[(dataset, case, method)][b]
            pairs = sorted(set(a) & set(o))
            x, y = [a[p][0] * 1e3 for p in pairs], [o[p][0] * 1e3 for p in pairs]
            cells = [f"{f(v):.1f}" for f in (statistics.mean, statistics.median, max) for v in (x, y)]
            lower = sum(u < v for u, v in zip(x, y))
            out.append(f"| {dataset} | {case} | {b} | {len(pairs)} | " + " | ".join(cells) + f" | {lower} |")
    return "\n".join(out)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("pairs_csv")
    p.add_argument("--against", help="another run's pairs.csv (or folder): compare the two for --method")
    p.add_argument("--method", default="partial")
    args = p.parse_args(argv)
    data = read(args.pairs_csv)
    if args.against:
        print(compare(data, read(args.against), args.method))
        return
    head = (
        "| method | pairs | coverage | mean PC-GAU | mean LB | median PC-GAU | median LB | worst PC-GAU | worst LB "
        "| MRE | PC-GAU better |\n|---|---|---|---|---|---|---|---|---|---|---|"
    )
    for dataset, case in sorted({k[:2] for k in data}):
        print(f"\n**{dataset}, {case}** (AGE x1e-3)\n\n{head}")
        for m in METHODS:
            if (dataset, case, m) in data:
                print(row(m, data[(dataset, case, m)]))


if __name__ == "__main__":
    main()
