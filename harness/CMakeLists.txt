# The host harness: CPU rendering of every renderer, scenes, the CLI.
add_library(octbench_harness STATIC cpu_render.cpp scenes.cpp sweep.cpp verify.cpp)
target_link_libraries(octbench_harness PUBLIC octbench_io octbench_core Threads::Threads)
target_compile_options(octbench_harness PRIVATE ${OCTBENCH_WARNINGS})

add_executable(octbench main.cpp)
target_link_libraries(octbench PRIVATE octbench_harness CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(octbench PRIVATE ${OCTBENCH_WARNINGS})

# GPU side (harness/gpu/, one .cu per renderer in variants/<name>/), only when
# CMake found nvcc. No global -maxrregcount or --use_fast_math (STYLE.md):
# register caps are per kernel (kRegisterCaps in harness/gpu/gpu_render.h).
if(OCTBENCH_HAVE_CUDA)
  find_package(CUDAToolkit REQUIRED)
  option(OCTBENCH_CUDA_PTXAS_VERBOSE "Print ptxas register/spill reports while building" OFF)
  set(OCTBENCH_CUDA_SPLIT_COMPILE "" CACHE STRING
      "nvcc --split-compile=N per renderer file (0 = all cores; empty = off)")

  # Every variants/<name>/<name>.cu is a renderer's kernels: adding a variant
  # needs no edit here, only a re-run of CMake (CONFIGURE_DEPENDS does it).
  file(GLOB OCTBENCH_GPU_RENDERERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/variants/*/*.cu)
  add_library(octbench_gpu STATIC gpu/device_scene.cpp gpu/gpu_render.cpp ${OCTBENCH_GPU_RENDERERS})
  target_link_libraries(octbench_gpu PUBLIC octbench_harness CUDA::cudart_static)
  target_compile_definitions(octbench_gpu PUBLIC OCTBENCH_HAVE_CUDA=1)
  # Static runtime: a binary carried to a GPU host needs no matching libcudart.
  set_target_properties(octbench_gpu PROPERTIES CUDA_RUNTIME_LIBRARY Static)
  # --expt-relaxed-constexpr: core/ calls std::numeric_limits<T>::infinity()
  # and other constexpr host functions from host/device code.
  target_compile_options(octbench_gpu PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:${OCTBENCH_WARNINGS}>
    $<$<COMPILE_LANGUAGE:CUDA>:-lineinfo --expt-relaxed-constexpr>)
  # Off only to test whether FMA contraction explains a GPU/CPU difference
  # (the CPU build does not contract); timings are taken with it on.
  option(OCTBENCH_CUDA_FMAD "Let nvcc contract a*b+c into FMA (nvcc's default)" ON)
  if(NOT OCTBENCH_CUDA_FMAD)
    target_compile_options(octbench_gpu PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--fmad=false>)
  endif()
  if(OCTBENCH_CUDA_PTXAS_VERBOSE)
    target_compile_options(octbench_gpu PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-Xptxas=-v>)
  endif()
  if(NOT OCTBENCH_CUDA_SPLIT_COMPILE STREQUAL "")
    target_compile_options(octbench_gpu PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--split-compile=${OCTBENCH_CUDA_SPLIT_COMPILE}>)
  endif()

  # Google Benchmark suite of the GPU renderers (harness/bench/bench.cpp).
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    # The commit and dirty flag are read at build time, not configure time,
    # so a result never names a stale commit. Where the tree has no git
    # metadata (a copy on a GPU host), pass -DOCTBENCH_GIT_SHA=<sha>
    # [-DOCTBENCH_GIT_DIRTY=1] when configuring.
    set(OCTBENCH_GIT_SHA "" CACHE STRING "Commit recorded in results when git is unavailable")
    set(OCTBENCH_GIT_DIRTY "" CACHE STRING "Dirty flag (0/1) recorded with OCTBENCH_GIT_SHA")
    set(OCTBENCH_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/octbench_git.h)
    add_custom_target(octbench_git_info
      COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${OCTBENCH_GIT_HEADER}
              -DSHA=${OCTBENCH_GIT_SHA} -DDIRTY=${OCTBENCH_GIT_DIRTY}
              -P ${PROJECT_SOURCE_DIR}/harness/bench/git_info.cmake
      BYPRODUCTS ${OCTBENCH_GIT_HEADER}
      COMMENT "Recording the git commit for octbench-bench")
    add_executable(octbench-bench bench/bench.cpp)
    add_dependencies(octbench-bench octbench_git_info)
    target_include_directories(octbench-bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
    target_link_libraries(octbench-bench PRIVATE octbench_gpu benchmark::benchmark)
    target_compile_options(octbench-bench PRIVATE ${OCTBENCH_WARNINGS})
    target_compile_definitions(octbench-bench PRIVATE
      OCTBENCH_CUDA_COMPILER_VERSION="${CMAKE_CUDA_COMPILER_VERSION}"
      OCTBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
  else()
    message(STATUS "octbench: Google Benchmark not found, no octbench-bench")
  endif()
endif()

if(OCTBENCH_HAVE_CUDA)
  target_link_libraries(octbench PRIVATE octbench_gpu)
endif()
