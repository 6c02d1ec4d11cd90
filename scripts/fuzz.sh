#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz/ with clang++-14 (ASan + UBSan)
# into build-fuzz/ and runs each for a bounded time or number of runs:
#   scripts/fuzz.sh              smoke: 20000 runs or 20 s per target
#   scripts/fuzz.sh 600          600 s per target
#   scripts/fuzz.sh -runs=1000000 [more libFuzzer flags]
# The corpus grows in build-fuzz/corpus/TARGET (seeded from tests/fuzz/corpus
# and tests/data); crash, leak, timeout and OOM inputs are left as
# build-fuzz/crashes/TARGET-*. Exits non-zero if any target failed.
set -uo pipefail
cd "$(dirname "$0")/.." || exit 2
CXX=${CXX:-clang++-14}
command -v "$CXX" >/dev/null || { echo "fuzz: $CXX not found (apt-get install clang-14 libclang-rt-14-dev)"; exit 2; }

if [ $# -eq 0 ]; then limits=(-runs=20000 -max_total_time=20)
elif [[ $1 =~ ^[0-9]+$ ]]; then limits=(-max_total_time="$1"); shift
else limits=(); fi

out=build-fuzz
mkdir -p "$out/crashes"
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer "-fsanitize=address,undefined" -fno-sanitize-recover=all -I.)
"$CXX" "${flags[@]}" -fsanitize=fuzzer-no-link -c io/volume_io.cpp -o "$out/volume_io.o" || exit 2

mkdir -p "$out/corpus/nrrd" "$out/corpus/sidecar"
cp tests/fuzz/corpus/nrrd/* tests/data/*.nrrd tests/data/*.nhdr "$out/corpus/nrrd/"
cp tests/fuzz/corpus/sidecar/* tests/data/*.json "$out/corpus/sidecar/"

failed=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export TMPDIR=$PWD/$out/tmp  # the targets' data dirs; a crashed run leaves its own behind
rm -rf "$TMPDIR" && mkdir -p "$TMPDIR"
for t in nrrd sidecar; do
  "$CXX" "${flags[@]}" -fsanitize=fuzzer "tests/fuzz/fuzz_$t.cpp" "$out/volume_io.o" -lz -o "$out/fuzz_$t" || exit 2
  echo "fuzz_$t: running ${limits[*]} $*"
  "$out/fuzz_$t" "$out/corpus/$t" -dict="tests/fuzz/$t.dict" -max_len=65536 -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$out/crashes/$t-" "${limits[@]}" "$@" >"$out/fuzz_$t.log" 2>&1
  rc=$?
  grep -E "^#[0-9]+[[:space:]]+DONE|^Done [0-9]+ runs|^stat::number_of_executed_units|^stat::peak_rss" "$out/fuzz_$t.log"
  if [ $rc -ne 0 ]; then
    failed=1
    echo "fuzz_$t: FAILED (exit $rc), see $out/fuzz_$t.log:"
    grep -E "ERROR|SUMMARY|Test unit written" "$out/fuzz_$t.log" | head -5
    echo "reproduce: $out/fuzz_$t $out/crashes/$t-<file>"
  fi
done
exit $failed
