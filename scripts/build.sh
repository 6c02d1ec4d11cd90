#!/usr/bin/env bash
# Configures and builds octbench in ./build (Release). The CUDA kernels are
# compiled too when nvcc is found (PATH, $CUDACXX or /usr/local/cuda); they
# need a GPU only to run (Ninja builds a new ./build; an existing one keeps
# its generator). Extra arguments go to cmake's configure step.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
args=(-DCMAKE_BUILD_TYPE=Release)
# A new build directory: Ninja and ccache where installed (scripts/build_args.sh).
. scripts/build_args.sh
new_build_args build
args+=("${build_args[@]}")
if [ -z "${CUDACXX:-}" ] && ! command -v nvcc >/dev/null && [ -x /usr/local/cuda/bin/nvcc ]; then
  args+=(-DCMAKE_CUDA_COMPILER=/usr/local/cuda/bin/nvcc)
fi
cmake -S . -B build "${args[@]}" "$@" >build-configure.log || { cat build-configure.log; exit 1; }
grep -E "octbench:" build-configure.log || true
cmake --build build -j"$(nproc)"
