# Sourced by scripts/build.sh and scripts/sanitize.sh: `new_build_args DIR` sets build_args to the configure
# arguments a new build directory DIR gets (an existing one keeps its own): Ninja where it is installed (it
# compiles one target's files while another's still compile), and ccache as the C++ and CUDA compiler
# launcher where it is installed (scripts/deps.sh installs it), so a fresh clone, as CI's, compiles only what
# the cache has not seen. The cache is keyed by paths relative to the repository (CCACHE_BASEDIR, and no
# working directory in the hash of -g objects), so clones in other folders share it; OCTBENCH_CCACHE=0
# builds without it.
new_build_args() {
  build_args=()
  [ -f "$1/CMakeCache.txt" ] && return 0
  command -v ninja >/dev/null && build_args+=(-G Ninja)
  if [ "${OCTBENCH_CCACHE:-1}" != 0 ] && command -v ccache >/dev/null; then
    build_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_CUDA_COMPILER_LAUNCHER=ccache)
  fi
  return 0
}
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"
