#!/usr/bin/env bash
# Builds the GPU host's binaries on this machine (nvcc compiles here without a
# GPU), so that a device call spends its time measuring instead of building
# (about 3.5 minutes a tree there, 7 for a change and its parent at once):
#   bash scripts/device_prebuild.sh NAME [SRC] [SHA]
# SRC (default: this repository) is configured in /tmp/octbench-prebuild-NAME
# with the device build's settings (Release, no OpenImageIO, register cap 0)
# and sm_90 code only (no PTX, which halves the binaries), and octbench,
# octbench-bench and gpu_render_test are packed with the one shared library
# the GPU host lacks (Debian's libbenchmark) into .device/prebuilt-NAME.tar.xz
# (about 22 MB: with the tracked tree and .device/data one archive fits a
# call's 64 MiB, two do not),
# with its commit SHA (default: SRC's HEAD) in BUILD_INFO. On the host,
# device_sweeps.sh unpacks it instead of building:
#   PREBUILT=.device/prebuilt-new.tar.xz SHA=... bash scripts/device_sweeps.sh build test ...
#   PREBUILT=.device/prebuilt-new.tar.xz SHA=... BASE_SHA=... bash scripts/device_sweeps.sh pair
#     (the parent built there from .device/base; PREBUILT_BASE= unpacks it too, where the carry allows)
# What makes the binaries run there: glibc (2.36 here, 2.39 there) and
# libstdc++ (g++ 12 here, 13 there) are backward compatible, the CUDA runtime
# is linked statically (gpu/CMakeLists.txt) and the host's driver runs CUDA
# 13.0 code; GoogleTest is linked statically.
set -euo pipefail
R=$(cd "$(dirname "$0")/.." && pwd)
NAME=${1:?usage: device_prebuild.sh NAME [SRC] [SHA]}
SRC=$(cd "${2:-$R}" && pwd)
SHA=${3:-$(git -C "$SRC" rev-parse HEAD 2>/dev/null || echo unknown)}
B=/tmp/octbench-prebuild-$NAME
OUT=$R/.device/prebuilt-$NAME.tar.xz
NVCC=${CUDACXX:-$(command -v nvcc || echo /usr/local/cuda/bin/nvcc)}
[ -x "$NVCC" ] || { echo "device_prebuild.sh: no nvcc (PATH, \$CUDACXX or /usr/local/cuda/bin)" >&2; exit 1; }
mkdir -p "$B" "$R/.device"
echo "prebuild $NAME: $SRC at ${SHA:0:12} in $B"
cmake -S "$SRC" -B "$B" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CUDA_COMPILER="$NVCC" -DCMAKE_CUDA_ARCHITECTURES=90-real \
  -DOCTBENCH_WITH_OIIO=OFF -DOCTBENCH_REGISTER_CAPS=0 -DOCTBENCH_GIT_SHA="$SHA" -DOCTBENCH_GIT_DIRTY=0 \
  > "$B/configure.log" || { tail -20 "$B/configure.log"; exit 1; }
grep -q "CMAKE_CUDA_COMPILER:.*nvcc" "$B/CMakeCache.txt" || { echo "device_prebuild.sh: CUDA not enabled" >&2; exit 1; }
s=$(date +%s)
cmake --build "$B" -j"$(nproc)" --target octbench octbench-bench gpu_render_test > "$B/build.log" 2>&1 \
  || { grep -m5 -i "error" "$B/build.log"; exit 1; }
echo "built in $(( $(date +%s) - s )) s"
P=$B/pack; rm -rf "$P"; mkdir -p "$P/harness" "$P/tests" "$P/lib"
cp "$B/harness/octbench" "$B/harness/octbench-bench" "$P/harness/"
cp "$B/tests/gpu_render_test" "$P/tests/"
# The shared libraries outside glibc, libstdc++ and zlib that the binaries need (libbenchmark.so.1debian).
ldd "$B/harness/octbench-bench" | awk '/=> \// {print $3}' | grep -v -E '/lib(c|m|stdc\+\+|gcc_s|z|pthread|dl|rt)\.so' \
  | xargs -r cp -L -t "$P/lib/"
printf 'sha %s\nsrc %s\nbuilt %s on %s, nvcc %s\n' "$SHA" "$SRC" "$(date -u +%FT%TZ)" "$(hostname)" \
  "$("$NVCC" --version | sed -n 's/.*release \([0-9.]*\).*/\1/p')" > "$P/BUILD_INFO"
# xz -9's 64 MiB window holds a whole binary, so the kernel images the three share are stored once (84 -> 22 MB).
tar -c -C "$P" . | xz -9 -T1 > "$OUT"
echo "$OUT: $(du -h "$OUT" | cut -f1) ($(ls "$P/lib" | tr '\n' ' '))"
