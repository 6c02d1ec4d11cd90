#!/usr/bin/env bash
# The whole study on this machine's GPU, from one command (issue 27): the
# bench suites (the thesis' FPS protocol, tables 6.1-6.5, schedules and
# cooperative slow rays, 2048^2, the resampled volumes), then the tables,
# plots and claims regenerated into one folder per card.
#
#   bash scripts/study.sh [--out DIR] [--quick] [--build DIR] [--data DIR] [--dry-run] [--help]
#
# Each stage runs octbench-bench in shards (--shard i/N): a shard's JSON is
# written when the shard ends and marked done, so an interrupted study
# resumes where it stopped (the same command again), redoing at most the
# shard in progress and losing no finished row. A progress line per shard
# says what runs and how long it took where it was measured (the full study
# on an H100, the quick one on an H200, both at 3697531).
# The analysis then merges each stage's shards (analysis/merge_results.py)
# and regenerates the tables (analysis/tables.py, analysis/thesis_tables.py,
# analysis/compare_runs.py, analysis/scaling.py); every result file holds
# the card, driver and commit (the bench's provenance context), and the
# folder's STUDY.md says which command, card, driver and commit made it.
# Last, cards.md (analysis/cards.py): this card beside every committed card
# under results/, FPS at 512x512 and G rays/s at 2048x2048 with each commit.
# Exit status: 0 done; 1 a shard failed (rerun to retry it); 2 a bad option;
# 4 measured, but an analysis step failed (analysis.log says which).
set -euo pipefail
R=$(cd "$(dirname "$0")/.." && pwd)

usage() {
  cat <<'EOF'
usage: scripts/study.sh [--out DIR] [--quick] [--build DIR] [--data DIR] [--dry-run] [--help]

  --out DIR    where the results go (default: results/<gpu-slug>/, the GPU's name in lower case with each
               run of other characters than a-z0-9 one '-', e.g. results/nvidia-h100-80gb-hbm3/)
  --quick      a short study: 4 volumes, 90-frame orbits, fewer axes (13 s on an H200; the full one 436 s on an H100)
  --build DIR  the build folder holding harness/octbench-bench (default: build/, made by scripts/build.sh)
  --data DIR   the datasets (default: $OCTBENCH_DATA, else ../shared/data)
  --dry-run    print the stages and their commands, run nothing
  --help       this text

Stages (each octbench-bench in shards; rerun the same command to resume):
  fps       the thesis' protocol: every renderer on every shared volume, L3, 512x512, 360 frames x 1 deg
  levels    table 6.1: macro-cell levels 2..5 on engine and the thesis' stand-ins (generic kernels)
  blocks    tables 6.3/6.4: block sizes and shapes (generic kernels)
  cache     table 6.5: the top tree levels in shared memory
  sched     schedules (blocks, persistent, spread) and cooperative slow rays (--coops -1,2)
  size2048  the throughput regime: 2048x2048, 90 frames
  scaled    engine and aneurism as shipped and resampled to 512 and 1024 on the longest side
  beam      the beam (--beams 0,8,16) at 2048x2048 on engine and aneurism (full study only; into beam/)
Then: tables.md, thesis/ (tables, plots, claims), coop.md, schedules.md, scaling.md, beam/beam{8,16}.md, STUDY.md and
cards.md (this card beside every committed card under results/) in the folder.
EOF
}

OUTDIR="" QUICK=0 BUILD=$R/build DATA=${OCTBENCH_DATA:-} DRY=0
while [ $# -gt 0 ]; do
  case $1 in
    --out) OUTDIR=${2:?--out needs a folder}; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --build) BUILD=${2:?--build needs a folder}; shift 2 ;;
    --data) DATA=${2:?--data needs a folder}; shift 2 ;;
    --dry-run) DRY=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "study.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done

BENCH=${OCTBENCH_BENCH:-$BUILD/harness/octbench-bench}  # OCTBENCH_BENCH: another binary (tests)
PY=/usr/bin/python3; [ -x $PY ] || PY=python3
if [ -z "$OUTDIR" ]; then
  gpu=$(nvidia-smi --query-gpu=name --format=csv,noheader 2>/dev/null | head -1 || true)
  [ -n "$gpu" ] || gpu=${OCTBENCH_GPU_NAME:-}
  if [ -z "$gpu" ] && [ $DRY = 0 ]; then
    echo "study.sh: no GPU found by nvidia-smi; the study measures GPU kernels (give --out DIR to name the folder)" >&2
    exit 1
  fi
  slug=$(printf '%s' "${gpu:-unknown-gpu}" | tr '[:upper:]' '[:lower:]' | sed 's/[^a-z0-9]\+/-/g; s/^-//; s/-$//')
  OUTDIR=$R/results/$slug
fi
mkdir -p "$OUTDIR/shards"
OUTDIR=$(cd "$OUTDIR" && pwd)
DATA_ARGS=(); [ -n "$DATA" ] && DATA_ARGS=(--data "$DATA")

# stage NAME SHARDS SECONDS_PER_SHARD FLAGS...: the stage's benchmarks in SHARDS shards, each skipped when
# its done-marker exists; SECONDS is one shard's length as measured at 3697531 (../shared/gpu-runs/3697531/:
# RUN.md; each shard's start is its merged file's context, octbench_shards): the full study on an H100
# 80GB HBM3, 429 s for all 13 shards (fps 10 s each, levels 31, blocks 88, cache 12, sched 53, size2048 6,
# scaled the remaining 27 s, the analysis included), and the beam's shard 7 s at 2d82d34 (436 s in all);
# --quick on an H200, 13 s (fps 2 each, levels 2,
# sched 2, size2048 1, scaled the remaining 4). MEASURED names the card in the progress line.
FAILED=0
stage() {
  local name=$1 shards=$2 secs=$3 i json; shift 3
  for ((i = 0; i < shards; ++i)); do
    json=$OUTDIR/shards/$name-$i-of-$shards.json
    if [ -f "$json.done" ]; then echo "[$name $((i + 1))/$shards] done already"; continue; fi
    echo "[$name $((i + 1))/$shards] about ${secs} s (measured on $MEASURED): octbench-bench $* --shard $i/$shards"
    [ $DRY = 1 ] && continue
    if "$BENCH" "${DATA_ARGS[@]}" "$@" --shard "$i/$shards" --benchmark_out="$json.part" \
         --benchmark_out_format=json > "$OUTDIR/shards/$name-$i-of-$shards.log" 2>&1; then
      mv "$json.part" "$json" && touch "$json.done"
    else
      echo "[$name $((i + 1))/$shards] failed (rc=$?): see shards/$name-$i-of-$shards.log" >&2
      FAILED=1
    fi
  done
}

if [ $DRY = 0 ]; then
  [ -x "$BENCH" ] || { echo "study.sh: no $BENCH (build first: bash scripts/build.sh, on a machine with nvcc)" >&2; exit 1; }
  "$BENCH" --octbench-help > /dev/null || { echo "study.sh: $BENCH does not run" >&2; exit 1; }
fi
if [ $QUICK = 1 ]; then MEASURED="an H200 at 3697531" TOTAL=13 ALSO=""
else MEASURED="an H100 at 3697531" TOTAL=436 ALSO=", the beam at 2d82d34"; fi
echo "study: $( [ $QUICK = 1 ] && echo quick || echo full ) study into $OUTDIR ($TOTAL s in all measured on $MEASURED$ALSO)"
K=--no-counters
if [ $QUICK = 1 ]; then
  Q=(--frames 90 --warmup 5)
  SETS=engine,aneurism,bonsai,headsq
  stage fps 2 2 "${Q[@]}" $K --levels 3 --datasets $SETS --renderers all
  stage levels 1 2 "${Q[@]}" $K --levels 2,3,4,5 --datasets engine --renderers dda,reference,fullstack,stackless --kernels generic
  stage sched 1 2 "${Q[@]}" $K --levels 3 --datasets engine,aneurism --renderers reference,fullstack,stackless \
    --kernels generic --schedules blocks,persistent,spread --coops -1,2
  stage size2048 1 1 --frames 20 --warmup 2 $K --levels 3 --datasets engine --renderers dda,reference,fullstack --size 2048x2048
  stage scaled 1 4 "${Q[@]}" $K --levels 3 --datasets engine,engine@512,engine@1024 --renderers dda,reference,fullstack,wide,esvo,oracle
else
  THESIS=engine,cranium@512x512x174,engine@1004x525x439
  stage fps 4 10 --levels 3 --renderers all
  stage levels 2 31 $K --levels 2,3,4,5 --datasets $THESIS --kernels generic
  stage blocks 2 88 $K --levels 3 --datasets $THESIS --kernels generic \
    --blocks 32x1,8x4,8x8,16x8,16x16,32x16,32x2,16x4,4x16,2x32,64x4,32x8,8x32
  stage cache 1 12 $K --levels 3 --datasets $THESIS --renderers dda,reference,fullstack,stackless --tree-caches none,shared
  stage sched 2 53 $K --levels 3 --renderers reference,fullstack,parentstore,skipstore,stackless,wide,esvo,oracle \
    --kernels generic --schedules blocks,persistent,spread --coops -1,2
  stage size2048 1 6 --frames 90 $K --levels 3 --datasets engine,aneurism --size 2048x2048
  stage scaled 1 27 $K --levels 3 --datasets engine,engine@512,engine@1024,aneurism,aneurism@512,aneurism@1024 \
    --renderers dda,reference,fullstack,stackless,wide,esvo,oracle --schedules blocks,spread
  # The beam (issue 32, core/beam.h) at 2048^2, in beam/ of its own (the tables read no beam runs);
  # measured at 2d82d34 (results/nvidia-h100-80gb-hbm3/beam/: its bench-beam2048).
  mkdir -p "$OUTDIR/beam/shards"
  OUTDIR=$OUTDIR/beam MEASURED="an H100 at 2d82d34" stage beam 1 7 --frames 90 $K --levels 3 --datasets engine,aneurism \
    --renderers dda,reference,fullstack,stackless,wide,esvo --beams 0,8,16 --size 2048x2048
fi
[ $DRY = 1 ] && { echo "dry run: nothing measured"; exit 0; }

# The analysis: each stage's shards merged, then the tables from the merged files only. A step that fails
# is reported (its output in analysis.log) and the rest still run.
echo "[analysis] merging shards and regenerating the tables (log: analysis.log)"
ANALYSIS_FAILED=0
: > "$OUTDIR/analysis.log"
analyse() {  # analyse OUTFILE CMD...: CMD's stdout to OUTFILE ('-': none), its stderr to analysis.log
  local out=$1; shift
  if [ "$out" = - ]; then "$@" >> "$OUTDIR/analysis.log" 2>&1; else "$@" > "$out" 2>> "$OUTDIR/analysis.log"; fi \
    || { echo "[analysis] failed: ${*##*/} (see analysis.log)" >&2; ANALYSIS_FAILED=1; }
}
for n in $(cd "$OUTDIR/shards" && ls ./*-of-*.json 2>/dev/null | sed 's|^\./||; s/-[0-9]*-of-[0-9]*\.json$//' | sort -u); do
  analyse - $PY "$R/analysis/merge_results.py" -o "$OUTDIR/bench-$n.json" "$OUTDIR"/shards/"$n"-*-of-*.json
done
[ -f "$OUTDIR/bench-fps.json" ] && analyse "$OUTDIR/tables.md" $PY "$R/analysis/tables.py" "$OUTDIR/bench-fps.json"
if [ -f "$OUTDIR/bench-sched.json" ]; then
  analyse - $PY "$R/analysis/compare_runs.py" "$OUTDIR/bench-sched.json" --axis coop=-1,2 --out "$OUTDIR/coop.md"
  analyse - $PY "$R/analysis/compare_runs.py" "$OUTDIR/bench-sched.json" --axis schedule=blocks,spread \
    --out "$OUTDIR/schedules.md"
fi
[ -f "$OUTDIR/bench-scaled.json" ] && analyse - $PY "$R/analysis/scaling.py" "$OUTDIR/bench-scaled.json" --out "$OUTDIR/scaling.md"
if ls "$OUTDIR"/beam/shards/beam-*-of-*.json > /dev/null 2>&1; then
  analyse - $PY "$R/analysis/merge_results.py" -o "$OUTDIR/beam/bench-beam.json" "$OUTDIR"/beam/shards/beam-*-of-*.json
  for b in 8 16; do
    analyse - $PY "$R/analysis/compare_runs.py" "$OUTDIR/beam/bench-beam.json" --axis beam=0,$b --out "$OUTDIR/beam/beam$b.md"
  done
fi
analyse - $PY "$R/analysis/thesis_tables.py" "$OUTDIR"
card=$(nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>/dev/null | head -1 || echo "unknown")
# The commit the binary was built from, as its results say (the source tree's git may be another commit, or a
# stale copy on a host without one): the first merged file's context.
first=$(ls "$OUTDIR"/bench-*.json 2>/dev/null | head -1)
commit=$([ -n "$first" ] && $PY -c 'import json, sys
c = json.load(open(sys.argv[1])).get("context", {})
print(c.get("octbench_git_sha", "unknown") + (" (dirty)" if c.get("octbench_git_dirty") in ("1", "true") else ""))' \
  "$first" 2>/dev/null || echo unknown)
{
  echo "# Study on ${card%%,*}"
  echo
  echo "Made by \`scripts/study.sh $( [ $QUICK = 1 ] && echo --quick )\` on $(date -u +%F), card ${card%%,*}, driver${card#*,},"
  echo "commit $commit (the binary's). Every bench JSON carries the same in its context (gpu, cuda_driver,"
  echo "octbench_git_sha). Shards are in shards/; the merged files are bench-STAGE.json; tables.md,"
  echo "coop.md, schedules.md, scaling.md, beam/ (the beam's runs apart) and thesis/ are regenerated from them;"
  echo "cards.md puts this card"
  echo "beside every committed card under results/ (analysis/cards.py)."
} > "$OUTDIR/STUDY.md"
# The last analysis step: this card beside the committed ones (results/*/), FPS at 512x512 and G rays/s at
# 2048x2048 per renderer and volume, each column with its commit.
analyse - $PY "$R/analysis/cards.py" "$OUTDIR" --out "$OUTDIR/cards.md"
if [ $FAILED = 1 ]; then echo "study: some shards failed (the same command again retries them): $OUTDIR"; exit 1; fi
if [ $ANALYSIS_FAILED = 1 ]; then echo "study: measured; some analysis steps failed (analysis.log): $OUTDIR"; exit 4; fi
echo "study: done: $OUTDIR (cards.md: this card beside the committed ones)"
