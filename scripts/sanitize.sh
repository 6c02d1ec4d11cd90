#!/usr/bin/env bash
# Builds the CPU side with AddressSanitizer + UndefinedBehaviorSanitizer in
# ./build-asan (RelWithDebInfo, no CUDA) and runs the whole CTest suite under
# them; any report aborts its test. Prints the wall time of build and tests.
# Extra arguments go to cmake's configure step. -Wno-maybe-uninitialized:
# under -fsanitize GCC 12 warns falsely inside libstdc++'s std::regex.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
start=$(date +%s)
. scripts/build_args.sh  # Ninja and ccache for a new build directory, as build.sh
new_build_args build-asan
mkdir -p build-asan
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all"
cmake -S . -B build-asan "${build_args[@]}" -DOCTBENCH_WITH_CUDA=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$san -Wno-maybe-uninitialized" -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san" "$@" \
  >build-asan/configure.log || { cat build-asan/configure.log; exit 1; }
cmake --build build-asan -j"$(nproc)"
built=$(date +%s)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
rc=0
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" || rc=$?
end=$(date +%s)
echo "sanitize: build $((built - start)) s, tests $((end - built)) s, total $((end - start)) s"
exit $rc
