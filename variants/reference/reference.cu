// GPU kernels of the macro-cell reference renderer (harness/gpu/kernels.cuh).
#include "harness/gpu/kernels.cuh"
#include "variants/reference/reference.h"

OCTBENCH_GPU_RENDERER(ReferenceTraversal)
