#!/usr/bin/env python3
"""Merge octbench results from shards into one file.

    analysis/merge_results.py -o results/bench.json shard-*.json      # octbench-bench JSON
    analysis/merge_results.py -o results/sweep.jsonl shard-*.jsonl    # octbench sweep logs

Sweep logs (JSON lines, one row per line, each with its "key"): rows are
concatenated in input order; a key in two inputs is an error unless the rows
are equal, and rows whose provenance (commit, dirty flag, build, GPU) differs
from the first row's are an error too (--allow-mismatch warns instead).
`render --stats` files need no merging (analysis/tables.py --agreement reads
them all).

Each shard (octbench-bench --shard i/N --benchmark_out=... --benchmark_out_format=json)
must come from the same GPU, driver, commit and protocol: the context keys in
MUST_AGREE are compared and a mismatch is an error (--allow-mismatch turns it
into a warning and records every shard's value). All runs are kept, in shard
order; a run name seen in two shards is an error, since shards partition the
sweep. The merged context is the first shard's, with "octbench_shards" listing
each input's file, host, date and shard. Python 3 standard library only.
"""

import argparse
import os
import json
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import kind  # noqa: E402

MUST_AGREE = (
    "gpu",
    "gpu_cc",
    "gpu_sm_count",
    "gpu_sm_clock_mhz",
    "gpu_mem_clock_mhz",
    "cuda_driver",
    "cuda_runtime",
    "octbench_git_sha",
    "octbench_git_dirty",
    "octbench_build_type",
    "octbench_nvcc",
    "octbench_protocol",
    "library_build_type",
)


def load(path):
    try:
        with open(path) as f:
            data = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"merge_results: {path}: {e}")
    if not isinstance(data, dict) or "context" not in data or "benchmarks" not in data:
        sys.exit(f"merge_results: {path}: not a Google Benchmark JSON file (no context/benchmarks)")
    return data


def run_key(run):
    # Repetitions and aggregates of one benchmark share its name.
    return (run.get("name"), run.get("run_type"), run.get("repetition_index"), run.get("aggregate_name"))


def merge(paths, allow_mismatch):
    files = [(p, load(p)) for p in paths]
    first_path, first = files[0]
    context = dict(first["context"])
    problems = []
    for key in MUST_AGREE:
        values = {p: d["context"].get(key) for p, d in files}
        if len(set(map(json.dumps, values.values()))) > 1:
            detail = ", ".join(f"{p}: {v!r}" for p, v in values.items())
            problems.append(f"context '{key}' differs: {detail}")
            context[key] = "MISMATCH"
            context[key + "_per_shard"] = values
    if context.get("octbench_git_dirty") not in (None, "0"):
        print(f"merge_results: warning: results come from a dirty or unknown tree "
              f"(octbench_git_dirty={context.get('octbench_git_dirty')!r})", file=sys.stderr)

    seen = {}
    runs = []
    for p, d in files:
        for run in d["benchmarks"]:
            k = run_key(run)
            if k in seen:
                problems.append(f"run {k[0]!r} ({k[1]}, repetition {k[2]}) is in both {seen[k]} and {p}")
            seen[k] = p
            runs.append(run)

    report(problems, allow_mismatch)

    context["octbench_shards"] = [
        {
            "file": p,
            "host_name": d["context"].get("host_name"),
            "date": d["context"].get("date"),
            "shard": d["context"].get("octbench_shard"),
            "runs": len(d["benchmarks"]),
            "errors": sum(1 for r in d["benchmarks"] if r.get("error_occurred")),
        }
        for p, d in files
    ]
    shards = {d["context"].get("octbench_shard") for _, d in files}
    counts = {s.split("/")[1] for s in shards if isinstance(s, str) and "/" in s}
    if len(counts) == 1:
        n = int(counts.pop())
        missing = sorted(set(f"{i}/{n}" for i in range(n)) - shards)
        if missing:
            print(f"merge_results: warning: shards missing: {', '.join(missing)}", file=sys.stderr)
    return {"context": context, "benchmarks": runs}


def report(problems, allow_mismatch):
    """Prints each problem (a warning with --allow-mismatch, else an error) and exits 1 on an error."""
    for msg in problems:
        print(f"merge_results: {'warning' if allow_mismatch else 'error'}: {msg}", file=sys.stderr)
    if problems and not allow_mismatch:
        sys.exit(1)


def merge_sweeps(paths, allow_mismatch):
    rows, seen, problems = [], {}, []
    prov0 = None
    for p in paths:
        with open(p) as f:
            for n, line in enumerate(f, 1):
                if not line.strip():
                    continue
                r = json.loads(line)
                prov = {k: v for k, v in r.get("provenance", {}).items() if k in MUST_AGREE}
                prov0 = prov if prov0 is None else prov0
                if prov != prov0:
                    problems.append(f"{p}:{n}: provenance differs from the first row's: {prov} vs {prov0}")
                k = r["key"]
                if k in seen:
                    if seen[k][1] != r:
                        problems.append(f"row {k!r} differs between {seen[k][0]} and {p}")
                    continue
                seen[k] = (p, r)
                rows.append(r)
    report(problems, allow_mismatch)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("inputs", nargs="+", help="shard JSON files")
    ap.add_argument("-o", "--output", required=True, help="merged JSON file")
    ap.add_argument("--allow-mismatch", action="store_true",
                    help="merge despite differing context or duplicate runs (recorded, warned)")
    args = ap.parse_args()
    kinds = {kind(p) for p in args.inputs}
    if kinds == {"sweep"}:
        rows = merge_sweeps(args.inputs, args.allow_mismatch)
        tmp = args.output + ".tmp"
        with open(tmp, "w") as f:
            for r in rows:
                f.write(json.dumps(r) + "\n")
        os.replace(tmp, args.output)
        print(f"merge_results: {len(rows)} sweep rows from {len(args.inputs)} files -> {args.output}")
        return
    if kinds != {"bench"}:
        sys.exit(f"merge_results: inputs must all be octbench-bench JSON or all sweep logs, got {sorted(kinds)}")
    merged = merge(args.inputs, args.allow_mismatch)
    tmp = args.output + ".tmp"
    with open(tmp, "w") as f:
        json.dump(merged, f, indent=2)
        f.write("\n")
    os.replace(tmp, args.output)
    errors = sum(1 for r in merged["benchmarks"] if r.get("error_occurred"))
    print(f"merge_results: {len(merged['benchmarks'])} runs from {len(args.inputs)} files -> {args.output}"
          + (f" ({errors} with errors)" if errors else ""))


if __name__ == "__main__":
    main()
