# The GPU layer over core/ (gpu/: texture accessors, the kernel template, the
# plain-data device scene view) and the library of every variant's kernels.
# Variants register with octbench_add_variant(name) (variants/CMakeLists.txt),
# NanoVDB's nanovdb_example() habit: no CMake file globs another folder.
# No global -maxrregcount or --use_fast_math (STYLE.md): register caps are
# per kernel (gpu/register_caps.h).
find_package(CUDAToolkit REQUIRED)

# Default "0": each cap is a full set of timed kernels per renderer, and the
# whole build must stay under 15 minutes on 2 cores with the specialised
# kernels (core/spec.h). The register-cap study (thesis 6.1.2, table 6.2)
# builds its caps on purpose, e.g. -DOCTBENCH_REGISTER_CAPS="0;32;40;48;64;96;128".
set(OCTBENCH_REGISTER_CAPS "0" CACHE STRING
    "Register caps compiled for every kernel (thesis 6.1.2); 0 = no cap, must be present")
if(NOT "0" IN_LIST OCTBENCH_REGISTER_CAPS)
  message(FATAL_ERROR "OCTBENCH_REGISTER_CAPS must contain 0 (no cap), got '${OCTBENCH_REGISTER_CAPS}'")
endif()
list(JOIN OCTBENCH_REGISTER_CAPS ", " OCTBENCH_REGISTER_CAPS_C)
message(STATUS "octbench: register caps compiled: ${OCTBENCH_REGISTER_CAPS_C}")
# A generated header, not a -D: nvcc splits a -D value at commas.
set(OCTBENCH_CAPS_DIR ${CMAKE_CURRENT_BINARY_DIR}/generated)
file(CONFIGURE OUTPUT ${OCTBENCH_CAPS_DIR}/octbench_register_caps.h
     CONTENT "// Generated from CMake's OCTBENCH_REGISTER_CAPS (gpu/CMakeLists.txt)\n#define OCTBENCH_REGISTER_CAPS @OCTBENCH_REGISTER_CAPS_C@\n")

add_library(octbench_kernels STATIC beam.cu cell_mask.cu)
target_include_directories(octbench_kernels PUBLIC ${OCTBENCH_CAPS_DIR})
target_link_libraries(octbench_kernels PUBLIC octbench_core CUDA::cudart_static)
# Static runtime: a binary carried to a GPU host needs no matching libcudart.
set_target_properties(octbench_kernels PROPERTIES CUDA_RUNTIME_LIBRARY Static)
# --expt-relaxed-constexpr: core/ calls std::numeric_limits<T>::infinity()
# and other constexpr host functions from host/device code.
target_compile_options(octbench_kernels PRIVATE -lineinfo --expt-relaxed-constexpr)
# The architectures compiled (CMAKE_CUDA_ARCHITECTURES, cmake/cuda_arch.cmake),
# for gpuAvailable()'s one-line refusal of a GPU this build has no code for
# (harness/gpu/gpu_render.cpp). INTERFACE: the g++ code over the kernels sees
# it, the kernels' nvcc lines do not; joined with commas, as ';' would split it.
set(OCTBENCH_CUDA_ARCHS_BUILT "${CMAKE_CUDA_ARCHITECTURES}")
if(OCTBENCH_CUDA_ARCHS_BUILT STREQUAL "native" AND DEFINED CMAKE_CUDA_ARCHITECTURES_NATIVE)
  set(OCTBENCH_CUDA_ARCHS_BUILT "${CMAKE_CUDA_ARCHITECTURES_NATIVE}")
endif()
list(JOIN OCTBENCH_CUDA_ARCHS_BUILT "," OCTBENCH_CUDA_ARCHS_BUILT)
target_compile_definitions(octbench_kernels INTERFACE OCTBENCH_CUDA_ARCHS="${OCTBENCH_CUDA_ARCHS_BUILT}")

option(OCTBENCH_CUDA_PTXAS_VERBOSE "Print ptxas register/spill reports while building" OFF)
set(OCTBENCH_CUDA_SPLIT_COMPILE "" CACHE STRING
    "nvcc --split-compile=N per renderer file (0 = all cores; empty = off)")
# Off only to test whether FMA contraction explains a GPU/CPU difference
# (the CPU build does not contract); timings are taken with it on.
option(OCTBENCH_CUDA_FMAD "Let nvcc contract a*b+c into FMA (nvcc's default)" ON)
if(NOT OCTBENCH_CUDA_FMAD)
  target_compile_options(octbench_kernels PRIVATE --fmad=false)
endif()
if(OCTBENCH_CUDA_PTXAS_VERBOSE)
  target_compile_options(octbench_kernels PRIVATE -Xptxas=-v)
endif()
if(NOT OCTBENCH_CUDA_SPLIT_COMPILE STREQUAL "")
  target_compile_options(octbench_kernels PRIVATE --split-compile=${OCTBENCH_CUDA_SPLIT_COMPILE})
endif()

# octbench_add_variant(name): compiles variants/<name>/<name>.cu (its
# OCTBENCH_GPU_RENDERER line) into octbench_kernels.
function(octbench_add_variant name)
  target_sources(octbench_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/${name}/${name}.cu)
endfunction()
