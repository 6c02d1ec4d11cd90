# octbench_select_cuda_architectures (cmake/cuda_arch.cmake, issue 27) with
# fake nvidia-smi and nvcc programs: every GPU case without a GPU.
#   cmake -DSOURCE_DIR=<repository> -DWORK_DIR=<scratch dir> -P tests/cuda_arch_test.cmake
cmake_minimum_required(VERSION 3.22)
foreach(v SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "cuda_arch_test: pass -D${v}=...")
  endif()
endforeach()
include(${SOURCE_DIR}/cmake/cuda_arch.cmake)

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/empty)
# Only the fakes' directories are searched: no real nvidia-smi is found.
unset(ENV{CUDAARCHS})
unset(ENV{CMAKE_PREFIX_PATH})
unset(ENV{CMAKE_PROGRAM_PATH})
unset(CMAKE_CUDA_ARCHITECTURES)
set(OCTBENCH_DETECT_CUDA_ARCH ON)

# A program at <dir>/<name> that prints `output` (a printf format) and exits
# with `rc`.
function(fake_program dir name output rc)
  file(MAKE_DIRECTORY ${dir})
  file(WRITE ${dir}/${name} "#!/bin/sh\nprintf '${output}'\nexit ${rc}\n")
  file(CHMOD ${dir}/${name} PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE)
endfunction()

set(failures 0)
# check(<case> <expected archs> <regex the reason must match> [args...]):
# selects with nvidia-smi from PATH=${WORK_DIR}/<case> (a fake written there
# beforehand, or none), and the extra arguments.
function(check name expected reason_regex)
  set(ENV{PATH} "${WORK_DIR}/${name}")
  octbench_select_cuda_architectures(archs reason ${ARGN})
  if(NOT archs STREQUAL expected OR NOT reason MATCHES "${reason_regex}")
    message(SEND_ERROR "cuda_arch_test ${name}: got '${archs}' (${reason}), "
                       "expected '${expected}' (reason matching '${reason_regex}')")
    math(EXPR f "${failures} + 1")
    set(failures ${f} PARENT_SCOPE)
  else()
    message(STATUS "cuda_arch_test ${name}: ${archs} (${reason})")
  endif()
endfunction()

# nvcc 13.0's targets (`nvcc --list-gpu-arch`): no 7.0 or 7.2.
set(nvcc13 ${WORK_DIR}/nvcc13/nvcc)
fake_program(${WORK_DIR}/nvcc13 nvcc
             "compute_75\\ncompute_80\\ncompute_86\\ncompute_87\\ncompute_88\\ncompute_89\\ncompute_90\\ncompute_100\\ncompute_110\\ncompute_103\\ncompute_120\\ncompute_121\\n" 0)
# A CUDA compiler that has no --list-gpu-arch (clang): no check.
set(nvcc_fails ${WORK_DIR}/nvcc_fails/nvcc)
fake_program(${WORK_DIR}/nvcc_fails nvcc "" 1)

# One GPU, as nvidia-smi --query-gpu=name,compute_cap prints it.
fake_program(${WORK_DIR}/rtx4090 nvidia-smi "NVIDIA GeForce RTX 4090, 8.9\\n" 0)
check(rtx4090 "89" "^detected: NVIDIA GeForce RTX 4090, compute capability 8\\.9$" NVCC ${nvcc13})
# A capability alone (--query-gpu=compute_cap).
fake_program(${WORK_DIR}/bare nvidia-smi "8.9\\n" 0)
check(bare "89" "^detected: compute capability 8\\.9$")
# Two kinds: each capability once, in order.
fake_program(${WORK_DIR}/mixed nvidia-smi "NVIDIA H100 80GB HBM3, 9.0\\r\\nNVIDIA A100-SXM4-80GB, 8.0\\r\\n" 0)
check(mixed "80;90" "^detected: NVIDIA H100 80GB HBM3, compute capability 9\\.0; NVIDIA A100-SXM4-80GB, compute capability 8\\.0$"
      NVCC ${nvcc13})
fake_program(${WORK_DIR}/mixed_bare nvidia-smi "8.0\\n9.0\\n" 0)
check(mixed_bare "80;90" "^detected: compute capability 8\\.0; compute capability 9\\.0$")
# Four alike.
fake_program(${WORK_DIR}/four nvidia-smi "NVIDIA H100 80GB HBM3, 9.0\\nNVIDIA H100 80GB HBM3, 9.0\\nNVIDIA H100 80GB HBM3, 9.0\\nNVIDIA H100 80GB HBM3, 9.0\\n" 0)
check(four "90" "^detected: 4x NVIDIA H100 80GB HBM3, compute capability 9\\.0$")
# Two-digit major, and the capabilities sorted as numbers.
fake_program(${WORK_DIR}/blackwell nvidia-smi "NVIDIA RTX PRO 6000, 12.0\\nNVIDIA L40, 8.9\\n" 0)
check(blackwell "89;120" "^detected: .*12\\.0.*8\\.9$" NVCC ${nvcc13})
# Volta with nvcc 12 (no NVCC check) and with nvcc 13 (not a target: default).
fake_program(${WORK_DIR}/v100 nvidia-smi "Tesla V100-SXM2-16GB, 7.0\\n" 0)
check(v100 "70" "^detected: Tesla V100-SXM2-16GB, compute capability 7\\.0$")
check(v100 "70" "^detected: Tesla V100" NVCC ${nvcc_fails})
check(v100 "90" "^default; no supported GPU found by nvidia-smi, skipped: Tesla V100-SXM2-16GB, compute capability 7\\.0 \\(not a target of nvcc\\); set -DCMAKE_CUDA_ARCHITECTURES=\\.\\.\\.$"
      NVCC ${nvcc13})
# Below 7.0: unsupported, the default; beside a supported one: that one.
fake_program(${WORK_DIR}/pascal nvidia-smi "6.1\\n" 0)
check(pascal "90" "^default; no supported GPU found by nvidia-smi, skipped: compute capability 6\\.1 \\(below 7\\.0\\); set -DCMAKE_CUDA_ARCHITECTURES")
fake_program(${WORK_DIR}/pascal_ampere nvidia-smi "NVIDIA GeForce GTX 1080, 6.1\\nNVIDIA GeForce RTX 3090, 8.6\\n" 0)
check(pascal_ampere "86" "^detected: NVIDIA GeForce RTX 3090, compute capability 8\\.6; skipped: NVIDIA GeForce GTX 1080, compute capability 6\\.1 \\(below 7\\.0\\)$")
# nvidia-smi fails (no driver), prints nothing, or prints no capability (an
# old driver): the default, as without a GPU.
fake_program(${WORK_DIR}/fails nvidia-smi "NVIDIA-SMI has failed because it could not communicate with the NVIDIA driver.\\n" 1)
check(fails "90" "^default; nvidia-smi failed \\(1\\), so no GPU detected; set -DCMAKE_CUDA_ARCHITECTURES=\\.\\.\\.$")
fake_program(${WORK_DIR}/silent nvidia-smi "" 0)
check(silent "90" "^default; no GPU found by nvidia-smi; set -DCMAKE_CUDA_ARCHITECTURES=\\.\\.\\.$")
fake_program(${WORK_DIR}/na nvidia-smi "[N/A]\\n" 0)
check(na "90" "^default; no GPU found by nvidia-smi;")
# No nvidia-smi at all: on PATH, or where NVIDIA_SMI points.
check(empty "90" "^default; no nvidia-smi found, so no GPU detected; set -DCMAKE_CUDA_ARCHITECTURES=\\.\\.\\.$")
check(empty "90" "^default; no nvidia-smi found" NVIDIA_SMI ${WORK_DIR}/empty/nvidia-smi)
# NVIDIA_SMI names the program, whatever PATH holds.
check(empty "89" "^detected: NVIDIA GeForce RTX 4090" NVIDIA_SMI ${WORK_DIR}/rtx4090/nvidia-smi)

# What the user set wins, and nvidia-smi is not asked.
set(CMAKE_CUDA_ARCHITECTURES "80-real;90a")
check(rtx4090 "80-real;90a" "^set by CMAKE_CUDA_ARCHITECTURES$")
unset(CMAKE_CUDA_ARCHITECTURES)
set(ENV{CUDAARCHS} "86")
check(rtx4090 "86" "^set by the CUDAARCHS environment variable$")
unset(ENV{CUDAARCHS})
# Detection off: the default though a GPU is there.
set(OCTBENCH_DETECT_CUDA_ARCH OFF)
check(rtx4090 "90" "^default; detection off \\(OCTBENCH_DETECT_CUDA_ARCH=OFF\\); set -DCMAKE_CUDA_ARCHITECTURES=\\.\\.\\.$")
set(OCTBENCH_DETECT_CUDA_ARCH ON)

if(failures GREATER 0)
  message(FATAL_ERROR "cuda_arch_test: ${failures} case(s) failed")
endif()
message(STATUS "cuda_arch_test: all cases passed")
