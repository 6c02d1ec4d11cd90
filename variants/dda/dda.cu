// GPU kernels of the plain DDA renderer (harness/gpu/kernels.cuh).
#include "harness/gpu/kernels.cuh"
#include "variants/dda/dda.h"

OCTBENCH_GPU_RENDERER(DdaTraversal)
