#!/usr/bin/env python3
"""The thesis comparison (issue #11): tables 6.1-6.6, the internal measurements,
the occupancy tables, plots and the claims table, from stored results alone.

    /usr/bin/python3 analysis/thesis_tables.py results/nvidia-h100-80gb-hbm3 [--out DIR] [--check] [--require-plots]

Reads every Google Benchmark JSON file under RESULTS_DIR (octbench-bench
output or analysis/merge_results.py output; other JSON, such as agreement/,
is skipped) and analysis/thesis_values.json, and writes into --out (default
RESULTS_DIR/thesis) a fixed set of files: one markdown and one CSV per table,
SVG plots (matplotlib; skipped with a message when it is missing) and an
index, README.md. A table whose data is absent is still written, with a line
"not measured yet (needs: <bench flags>)", so the set of files never changes.

--check regenerates into a temporary folder and compares byte for byte with
--out; it exits 1 listing the files that differ, are missing or are extra.
Without matplotlib the plots are left out of the comparison, unless
--require-plots is given (then it fails).

Benchmarks are read by octbench_results.py (load_records), the one reader of
octbench-bench JSON: the axes of a benchmark (bench_axes) come from its
top-level keys (renderer, dataset, iso, macro_levels, block,
threads_per_block, reg_cap, placement, size, precache or tree_cache), else
from `label` as key=value pairs, else from the name, token by token by
pattern (L3, iso80, 256thr, 16x16, reg0, tex3d-tex2d, 512x512,
precache/smem/treecache, generic ...), never by position; the first two
tokens no pattern claims are the renderer and the dataset. The kernel:
`kernel_request` (auto | generic, octbench-bench --kernels) and `kernel` (the
one that ran) from the label; results without them ran the generic kernel
(generic, generic). Of repeated runs the "median" aggregate is used when
present, else the median of the repetitions (a single run as is). The tables
are built by the package analysis/thesis/, one module per table.

Determinism: inputs are sorted, numbers formatted with fixed precision, no
dates or host names of this run are written, and plots use the Agg backend,
a fixed SVG hash salt, no metadata dates and text kept as text.
Tables need only the standard library.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import occupancy as occ  # noqa: E402
from thesis.build import check, generate  # noqa: E402  (the tables: analysis/thesis/, one module each)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", metavar="RESULTS_DIR", help="a results/<card>/ folder")
    ap.add_argument("--out", help="output folder (default RESULTS_DIR/thesis)")
    ap.add_argument("--check", action="store_true", help="compare a fresh regeneration with --out; exit 1 on a difference")
    ap.add_argument("--require-plots", action="store_true", help="fail when matplotlib is missing")
    ap.add_argument("--no-plots", action="store_true", help="write the tables only")
    ap.add_argument("--values", default=occ.THESIS_VALUES, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if not os.path.isdir(args.results):
        ap.error("{}: not a folder".format(args.results))
    out = args.out or os.path.join(args.results, "thesis")
    if args.check:
        return check(args.results, out, args.require_plots, args.values)
    written, msg = generate(args.results, out, args.values, plots=not args.no_plots)
    if msg and not args.no_plots:
        print("thesis_tables: " + msg, file=sys.stderr)
    print("thesis_tables: wrote {} files to {}".format(len(written), out))
    return 1 if (msg and args.require_plots) else 0


if __name__ == "__main__":
    sys.exit(main())
