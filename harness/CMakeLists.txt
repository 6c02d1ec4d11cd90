# The host harness, by concern: cpu/ (the CPU loop), check/ (images and rays
# against each other and the truth: verify, stability, error metrics),
# record/ (what leaves as results: provenance and records, the sweep log,
# launch timelines), auto/ (--renderer auto), gpu/ (the GPU backend),
# bench/ (octbench-bench), commands/ (one file per subcommand); the shared
# pieces (options, data directory, datasets, scenes, the backend seam) at
# the top. In layers:
#   octbench_harness  CPU rendering of every renderer, scenes, the stability
#                     registry, the sweep log, the data directory, the launch timeline's
#                     summary
#   octbench_backend  the GPU seam (backend.h): harness/gpu/ over the kernels
#                     where nvcc was found, else the CPU-only stub
#   octbench_app      options and the launch axes, Session, results, verification (over
#                     Session) and the subcommands (commands/)
#   octbench          main.cpp: the wiring; octbench-bench: bench/bench.cpp
add_library(octbench_harness STATIC cpu/cpu_render.cpp check/error_metrics.cpp scenes.cpp record/sweep.cpp
            data_dir.cpp check/stability.cpp check/stability_cases_rays.cpp
            check/stability_cases_volumes.cpp check/stability_cases_masks.cpp record/tile_times.cpp
            record/probe_report.cpp)
target_link_libraries(octbench_harness PUBLIC octbench_io octbench_core nlohmann_json::nlohmann_json Threads::Threads)
target_compile_options(octbench_harness PRIVATE ${OCTBENCH_WARNINGS})
# The fallback of repositoryRoot() (data_dir.h) where the executable is not
# inside a source tree.
set_source_files_properties(data_dir.cpp PROPERTIES COMPILE_DEFINITIONS OCTBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(OCTBENCH_HAVE_CUDA)
  # The GPU backend: device scenes, launches, the FPS protocol; the kernels
  # themselves are octbench_kernels (gpu/CMakeLists.txt).
  add_library(octbench_gpu STATIC gpu/device_scene.cpp gpu/gpu_device.cpp gpu/gpu_render.cpp)
  target_link_libraries(octbench_gpu PUBLIC octbench_harness octbench_kernels)
  target_compile_options(octbench_gpu PRIVATE ${OCTBENCH_WARNINGS})
  add_library(octbench_backend STATIC gpu/backend_cuda.cpp)
  target_link_libraries(octbench_backend PUBLIC octbench_gpu)
else()
  add_library(octbench_backend STATIC backend_cpu.cpp)
  target_link_libraries(octbench_backend PUBLIC octbench_harness)
endif()
target_compile_options(octbench_backend PRIVATE ${OCTBENCH_WARNINGS})

# Provenance (record/results.cpp): the commit and dirty flag are read at build time,
# not configure time, so a result never names a stale commit. Where the tree
# has no git metadata (a copy on a GPU host), pass -DOCTBENCH_GIT_SHA=<sha>
# [-DOCTBENCH_GIT_DIRTY=1] when configuring.
set(OCTBENCH_GIT_SHA "" CACHE STRING "Commit recorded in results when git is unavailable")
set(OCTBENCH_GIT_DIRTY "" CACHE STRING "Dirty flag (0/1) recorded with OCTBENCH_GIT_SHA")
set(OCTBENCH_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/octbench_git.h)
add_custom_target(octbench_git_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${OCTBENCH_GIT_HEADER}
          -DSHA=${OCTBENCH_GIT_SHA} -DDIRTY=${OCTBENCH_GIT_DIRTY}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_info.cmake
  BYPRODUCTS ${OCTBENCH_GIT_HEADER}
  COMMENT "Recording the git commit for results")
if(OCTBENCH_HAVE_CUDA)
  set(fmad_flag ${OCTBENCH_CUDA_FMAD})
  set(nvcc_version ${CMAKE_CUDA_COMPILER_VERSION})
else()
  set(fmad_flag "none")
  set(nvcc_version "none")
endif()

add_library(octbench_app STATIC options.cpp launch_axes.cpp session.cpp record/results.cpp auto/auto_select.cpp
            commands/info.cpp commands/render.cpp commands/run.cpp commands/verify.cpp commands/sweep.cpp
            commands/resample.cpp commands/error.cpp commands/stability.cpp commands/steps.cpp
            commands/probe.cpp check/stability_session.cpp check/verify.cpp)
add_dependencies(octbench_app octbench_git_info)
target_link_libraries(octbench_app PUBLIC octbench_backend CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(octbench_app PRIVATE ${OCTBENCH_WARNINGS})
set_source_files_properties(record/results.cpp PROPERTIES
  INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMPILE_DEFINITIONS "OCTBENCH_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";OCTBENCH_CXX_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";OCTBENCH_CUDA_COMPILER_VERSION=\"${nvcc_version}\";OCTBENCH_CUDA_FMAD_FLAG=\"${fmad_flag}\"")

add_executable(octbench main.cpp)
target_link_libraries(octbench PRIVATE octbench_app)
target_compile_options(octbench PRIVATE ${OCTBENCH_WARNINGS})

# Google Benchmark suite of the GPU renderers (harness/bench/bench.cpp).
if(OCTBENCH_HAVE_CUDA)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(octbench-bench bench/bench.cpp bench/bench_options.cpp)
    target_link_libraries(octbench-bench PRIVATE octbench_app benchmark::benchmark)
    target_compile_options(octbench-bench PRIVATE ${OCTBENCH_WARNINGS})
  else()
    message(STATUS "octbench: Google Benchmark not found, no octbench-bench")
  endif()
endif()
