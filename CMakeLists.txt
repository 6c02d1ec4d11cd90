cmake_minimum_required(VERSION 3.22)
project(octbench LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OCTBENCH_WITH_OIIO "Write PNG/EXR images through OpenImageIO" ON)
option(OCTBENCH_WITH_CUDA "Build the CUDA kernels when nvcc is found" ON)
option(OCTBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)

# CUDA is optional: the CPU build and every test work without nvcc. The
# kernels' architectures (cmake/cuda_arch.cmake, issue 27): the user's
# CMAKE_CUDA_ARCHITECTURES (or CUDAARCHS), else every compute capability that
# nvidia-smi reports here, else 90. nvidia-smi is the only probe: no CUDA
# program is compiled or run at configure time (STYLE.md: pbrt-v4's CI has to
# work around that), and without nvidia-smi or a GPU the result is 90.
option(OCTBENCH_DETECT_CUDA_ARCH
       "Without CMAKE_CUDA_ARCHITECTURES, build for the GPUs nvidia-smi reports (else 90)" ON)
set(OCTBENCH_HAVE_CUDA OFF)
if(OCTBENCH_WITH_CUDA)
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/cuda_arch.cmake)
    octbench_select_cuda_architectures(OCTBENCH_CUDA_ARCHS_SELECTED OCTBENCH_CUDA_ARCHS_REASON
                                       NVCC "${CMAKE_CUDA_COMPILER}")
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES ${OCTBENCH_CUDA_ARCHS_SELECTED})
    endif()
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    set(OCTBENCH_HAVE_CUDA ON)
    message(STATUS "octbench: CUDA architectures ${CMAKE_CUDA_ARCHITECTURES} (${OCTBENCH_CUDA_ARCHS_REASON})")
  endif()
endif()
message(STATUS "octbench: CUDA kernels ${OCTBENCH_HAVE_CUDA}")

find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
if(OCTBENCH_WITH_OIIO)
  # Debian 12's OpenImageIOConfig.cmake names OpenCV include paths that are
  # not installed with libopenimageio-dev, so use its pkg-config file.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO Imath)
endif()

set(OCTBENCH_WARNINGS -Wall -Wextra -Wshadow -Wno-unknown-pragmas)

# Header-only shared core (core/) and variants (variants/<name>/).
add_library(octbench_core INTERFACE)
target_include_directories(octbench_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

# Host-side input/output: volume loaders and image writers.
add_library(octbench_io STATIC io/volume_io.cpp io/image_io.cpp io/nrrd_write.cpp io/resample.cpp)
target_link_libraries(octbench_io PUBLIC octbench_core nlohmann_json::nlohmann_json PRIVATE ZLIB::ZLIB)
target_compile_options(octbench_io PRIVATE ${OCTBENCH_WARNINGS})
if(OCTBENCH_WITH_OIIO)
  target_compile_definitions(octbench_io PUBLIC OCTBENCH_WITH_OIIO=1)
  target_link_libraries(octbench_io PRIVATE PkgConfig::OIIO)
endif()

# The GPU layer (gpu/) and the variants' kernels (variants/CMakeLists.txt:
# one octbench_add_variant() each), only where nvcc was found.
if(OCTBENCH_HAVE_CUDA)
  add_subdirectory(gpu)
  add_subdirectory(variants)
endif()

add_subdirectory(harness)

if(OCTBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
