// GPU kernels of the full index stack renderer (harness/gpu/kernels.cuh).
#include "harness/gpu/kernels.cuh"
#include "variants/fullstack/fullstack.h"

OCTBENCH_GPU_RENDERER(FullStackTraversal)
