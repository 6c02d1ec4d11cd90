#!/usr/bin/env bash
# Makes .device/ (ignored by git, so a fresh checkout has none) ready for a
# GPU-host call of scripts/device_sweeps.sh, and prints what to carry:
#   bash scripts/device_prepare.sh [SHA] [BASE_SHA]
#   .device/cli11     CLI11's headers and CMake config (Debian's libcli11-dev; the host lacks it)
#   .device/data      a copy of the datasets ($OCTBENCH_DATA, else ../shared/data)
#   .device/base      BASE_SHA's source tree without results/ (the parent `pair` and `compare` build)
#   .device/prebuilt-new.tar.xz  this tree's binaries (scripts/device_prebuild.sh, about 8 minutes
#                     on the 2-core machine), labelled SHA
# SHA defaults to the newest commit that changed what the binaries are built
# from; a later one may be named instead (e.g. to match earlier runs' labels)
# only when the built sources are the same, which is checked, as is a clean
# work tree there. An archive whose BUILD_INFO already names SHA is kept.
# BASE_SHA (default f3541a9, the kernels before the read-ahead) is the parent
# that pair and compare measure the change against.
set -euo pipefail
R=$(cd "$(dirname "$0")/.." && pwd); cd "$R"
# What the binaries are built from or read (tests/data: gpu_render_test's volumes). tests/CMakeLists.txt
# also registers the Python tests, so a commit that adds one counts too (040bfbe; the kernels last
# changed in c05591f). git's pathspec * crosses /, so tests/*.cpp takes tests/fuzz/ in as well.
BUILT=(core gpu variants harness io truth cmake CMakeLists.txt 'tests/*.cpp' 'tests/*.h' tests/CMakeLists.txt tests/data)
SHA=${1:-$(git log -1 --format=%h -- "${BUILT[@]}")}
BASE_SHA=${2:-f3541a9}
git rev-parse -q --verify "$SHA^{commit}" > /dev/null || { echo "device_prepare.sh: no commit $SHA" >&2; exit 2; }
git rev-parse -q --verify "$BASE_SHA^{commit}" > /dev/null || { echo "device_prepare.sh: no commit $BASE_SHA" >&2; exit 2; }
SHA=$(git rev-parse --short=7 "$SHA")
changed=$( { git diff --name-only "$SHA" -- "${BUILT[@]}"; git status --porcelain -- "${BUILT[@]}"; } | sort -u)
if [ -n "$changed" ]; then
  echo "device_prepare.sh: the built sources here differ from $SHA's:" >&2
  head <<< "$changed" >&2
  exit 2
fi
mkdir -p .device
if [ ! -f .device/cli11/share/cmake/CLI11/CLI11Config.cmake ]; then
  [ -f /usr/share/cmake/CLI11/CLI11Config.cmake ] || { echo "device_prepare.sh: install libcli11-dev (scripts/deps.sh)" >&2; exit 1; }
  [ -d /usr/include/CLI ] || { echo "device_prepare.sh: no /usr/include/CLI (libcli11-dev)" >&2; exit 1; }
  rm -rf .device/cli11 && mkdir -p .device/cli11/include .device/cli11/share/cmake
  cp -r /usr/include/CLI .device/cli11/include/
  cp -r /usr/share/cmake/CLI11 .device/cli11/share/cmake/
  echo "cli11: copied from libcli11-dev"
fi
DATA=${OCTBENCH_DATA:-$R/../shared/data}
# Copied again whenever a volume there differs from (or is missing in) .device/data.
ls "$DATA"/*.nrrd > /dev/null 2>&1 || { echo "device_prepare.sh: no datasets in $DATA (set OCTBENCH_DATA)" >&2; exit 1; }
if ! (for f in "$DATA"/*.nrrd; do cmp -s "$f" ".device/data/${f##*/}" || exit 1; done); then
  rm -rf .device/data.tmp && mkdir -p .device/data.tmp
  cp "$DATA"/*.nrrd .device/data.tmp/
  cp "$DATA"/README.md .device/data.tmp/ 2>/dev/null || true
  rm -rf .device/data && mv .device/data.tmp .device/data
  echo "data: $(ls .device/data/*.nrrd | wc -l) volumes from $DATA"
fi
if [ "$(cat .device/base/.sha 2>/dev/null)" != "$(git rev-parse "$BASE_SHA")" ]; then
  rm -rf .device/base && mkdir -p .device/base
  git archive "$BASE_SHA" | tar -x -C .device/base
  rm -rf .device/base/results
  git rev-parse "$BASE_SHA" > .device/base/.sha
  echo "base: $BASE_SHA's tree, results/ left out"
fi
# The archive's commit (device_prebuild.sh writes it as given: short or full) against SHA.
have=$( { tar -xJOf .device/prebuilt-new.tar.xz ./BUILD_INFO 2>/dev/null || true; } | sed -n 's/^sha //p')
if [ -n "$have" ] && [ "$(git rev-parse -q --verify "$have^{commit}" || true)" = "$(git rev-parse "$SHA")" ]; then
  echo "prebuilt-new: kept (sha $SHA)"
else
  bash scripts/device_prebuild.sh new "$R" "$SHA"
fi
# Two calls this makes ready. pair (a change against BASE_SHA) carries the parent's tree too; coop (issue 26's
# cooperative slow rays against the plain generic kernel, one binary) does not. results/ (most of the tracked
# tree) is not needed on the host: move it out of the work tree for the call and back after.
tracked=$( { git ls-files -z -- . ':!results' | du -cb --files0-from=- 2>/dev/null || true; } | tail -1 | cut -f1)
for call in pair coop; do
  if [ $call = pair ]; then CARRY=(.device/data .device/prebuilt-new.tar.xz .device/base .device/cli11)
    STAGES="pair scaled"; ENV="SHA=$SHA BASE_SHA=$BASE_SHA"
  else CARRY=(.device/data .device/prebuilt-new.tar.xz .device/cli11); STAGES="build test coop"; ENV="SHA=$SHA"; fi
  carried=$(du -cb "${CARRY[@]}" | tail -1 | cut -f1)
  echo "$call: carry [$(printf '"%s", ' "${CARRY[@]}" | sed 's/, $//')]: $(( (tracked + carried) >> 20 )) MiB with the tracked tree but results/ (limit 64)"
  echo "  mv results /tmp/results-hold; run: PREBUILT=.device/prebuilt-new.tar.xz $ENV bash scripts/device_sweeps.sh $STAGES; mv /tmp/results-hold results"
done
echo "(pair is about 450 s, scaled up to 150 more; coop about 6 minutes: each stage packs what it finished)"
