# The CUDA architectures the kernels are built for (issue 27: any NVIDIA GPU
# of compute capability 7.0 or newer). In order:
#   1. CMAKE_CUDA_ARCHITECTURES where the user set it (-D or the cache);
#   2. CMake's CUDAARCHS environment variable;
#   3. with OCTBENCH_DETECT_CUDA_ARCH (default ON), every distinct compute
#      capability of this machine's GPUs, as nvidia-smi reports them
#      ("8.9" -> 89; "8.0" and "9.0" -> "80;90");
#   4. else 90 (H100), as before issue 27.
#
# STYLE.md says never probe a GPU at configure time: pbrt-v4 compiles and runs
# a CUDA program there, and its CI has to work around that. Here nothing is
# compiled or run on a GPU: only the driver's query tool, nvidia-smi, is
# asked. Where it is not installed, fails or names no GPU (a CI machine), the
# selection is the default, exactly as before, and the cost is one
# find_program. The runtime side (harness/gpu/gpu_render.cpp gpuAvailable)
# refuses, in one line, a GPU the binary has no code for.
#
# Used by the top-level CMakeLists.txt and by tests/cuda_arch_test.cmake
# (cmake -P), so it reads only its arguments, the variables named above and
# the environment.

set(OCTBENCH_DEFAULT_CUDA_ARCHITECTURES 90)
# Volta: the oldest GPUs the kernels are written for (issue 27).
set(OCTBENCH_MIN_CUDA_CAPABILITY 70)

# octbench_select_cuda_architectures(<out_var> <out_reason_var>
#                                    [NVIDIA_SMI <program>] [NVCC <program>])
# Sets <out_var> to the list for CMAKE_CUDA_ARCHITECTURES and <out_reason_var>
# to where it came from, e.g. "detected: NVIDIA GeForce RTX 4090, compute
# capability 8.9" or "default; no nvidia-smi found; set
# -DCMAKE_CUDA_ARCHITECTURES=...". NVIDIA_SMI: the program to ask (default:
# nvidia-smi found on PATH and the system's program directories). NVCC: a
# compiler whose `--list-gpu-arch` tells which capabilities it can build for
# (CUDA 13 dropped 7.0 and 7.2); a detected GPU it cannot build for is left
# out with a warning. Without NVCC, or where that command fails (clang),
# that check is skipped.
function(octbench_select_cuda_architectures out_var reason_var)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "NVIDIA_SMI;NVCC" "")
  set(default ${OCTBENCH_DEFAULT_CUDA_ARCHITECTURES})
  set(hint "set -DCMAKE_CUDA_ARCHITECTURES=...")

  if(DEFINED CMAKE_CUDA_ARCHITECTURES)
    set(${out_var} "${CMAKE_CUDA_ARCHITECTURES}" PARENT_SCOPE)
    set(${reason_var} "set by CMAKE_CUDA_ARCHITECTURES" PARENT_SCOPE)
    return()
  endif()
  if(NOT "$ENV{CUDAARCHS}" STREQUAL "")
    set(${out_var} "$ENV{CUDAARCHS}" PARENT_SCOPE)
    set(${reason_var} "set by the CUDAARCHS environment variable" PARENT_SCOPE)
    return()
  endif()
  if(DEFINED OCTBENCH_DETECT_CUDA_ARCH AND NOT OCTBENCH_DETECT_CUDA_ARCH)
    set(${out_var} ${default} PARENT_SCOPE)
    set(${reason_var} "default; detection off (OCTBENCH_DETECT_CUDA_ARCH=OFF); ${hint}" PARENT_SCOPE)
    return()
  endif()

  # nvidia-smi only: no CUDA program is compiled or run (see the top).
  unset(octbench_smi)
  if(DEFINED arg_NVIDIA_SMI)
    set(smi "${arg_NVIDIA_SMI}")
  else()
    find_program(octbench_smi nvidia-smi NO_CACHE)
    set(smi "${octbench_smi}")
  endif()
  if(NOT smi OR NOT EXISTS "${smi}")
    set(${out_var} ${default} PARENT_SCOPE)
    set(${reason_var} "default; no nvidia-smi found, so no GPU detected; ${hint}" PARENT_SCOPE)
    return()
  endif()
  execute_process(COMMAND "${smi}" --query-gpu=name,compute_cap --format=csv,noheader
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_QUIET TIMEOUT 30)
  if(NOT rc STREQUAL "0")
    set(${out_var} ${default} PARENT_SCOPE)
    set(${reason_var} "default; nvidia-smi failed (${rc}), so no GPU detected; ${hint}" PARENT_SCOPE)
    return()
  endif()

  # One line per GPU: "NVIDIA GeForce RTX 4090, 8.9" (or a bare "8.9"); a
  # line without a capability (an old driver's "[N/A]") is no GPU.
  string(REPLACE ";" "," out "${out}")
  string(REPLACE "\r" "" out "${out}")
  string(REPLACE "\n" ";" lines "${out}")
  set(gpus "")      # "<name>, compute capability X.Y", one per GPU
  set(caps "")      # the capability of each entry of gpus, e.g. 89
  foreach(line IN LISTS lines)
    string(STRIP "${line}" line)
    if(line MATCHES "^(.*[^ ,]) *, *([0-9]+)\\.([0-9])$")
      set(what "${CMAKE_MATCH_1}, compute capability ${CMAKE_MATCH_2}.${CMAKE_MATCH_3}")
    elseif(line MATCHES "^()([0-9]+)\\.([0-9])$")
      set(what "compute capability ${CMAKE_MATCH_2}.${CMAKE_MATCH_3}")
    else()
      continue()
    endif()
    math(EXPR cap "${CMAKE_MATCH_2} * 10 + ${CMAKE_MATCH_3}")
    list(APPEND gpus "${what}")
    list(APPEND caps ${cap})
  endforeach()
  if(NOT gpus)
    set(${out_var} ${default} PARENT_SCOPE)
    set(${reason_var} "default; no GPU found by nvidia-smi; ${hint}" PARENT_SCOPE)
    return()
  endif()

  # What the compiler can build for, e.g. "75;80;86;...;121" (nvcc 13.0).
  set(buildable "")
  if(arg_NVCC)
    execute_process(COMMAND "${arg_NVCC}" --list-gpu-arch
                    RESULT_VARIABLE nvcc_rc OUTPUT_VARIABLE nvcc_out ERROR_QUIET TIMEOUT 30)
    if(nvcc_rc STREQUAL "0")
      string(REGEX MATCHALL "compute_[0-9]+" buildable "${nvcc_out}")
      list(TRANSFORM buildable REPLACE "compute_" "")
    endif()
  endif()

  # The GPUs kept (once each, "8x <name>" for eight alike) and those left out.
  set(selected "")
  set(kept "")
  set(skipped "")
  set(seen "")
  foreach(what cap IN ZIP_LISTS gpus caps)
    if(what IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${what}")
    set(count 0)
    foreach(other IN LISTS gpus)
      if(other STREQUAL what)
        math(EXPR count "${count} + 1")
      endif()
    endforeach()
    set(label "${what}")
    if(count GREATER 1)
      set(label "${count}x ${what}")
    endif()
    if(cap LESS OCTBENCH_MIN_CUDA_CAPABILITY)
      message(WARNING "octbench: ${label}: unsupported, octbench's kernels need compute capability 7.0 "
                      "or newer; not building for it")
      list(APPEND skipped "${label} (below 7.0)")
    elseif(buildable AND NOT cap IN_LIST buildable)
      list(JOIN buildable " " buildable_c)
      message(WARNING "octbench: ${label}: ${arg_NVCC} cannot build for it (its targets: ${buildable_c}); "
                      "not building for it. CUDA 13 dropped compute capability 7.0 and 7.2: use CUDA 12 there")
      list(APPEND skipped "${label} (not a target of nvcc)")
    else()
      list(APPEND selected ${cap})
      list(APPEND kept "${label}")
    endif()
  endforeach()

  list(JOIN skipped "; " skipped_c)
  if(NOT selected)
    set(${out_var} ${default} PARENT_SCOPE)
    set(${reason_var} "default; no supported GPU found by nvidia-smi, skipped: ${skipped_c}; ${hint}" PARENT_SCOPE)
    return()
  endif()
  list(REMOVE_DUPLICATES selected)
  list(SORT selected COMPARE NATURAL)
  list(JOIN kept "; " kept_c)
  set(reason "detected: ${kept_c}")
  if(skipped)
    string(APPEND reason "; skipped: ${skipped_c}")
  endif()
  set(${out_var} "${selected}" PARENT_SCOPE)
  set(${reason_var} "${reason}" PARENT_SCOPE)
endfunction()
