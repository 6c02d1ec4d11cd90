// GPU kernels of the wide occupancy-tree traversal (gpu/kernels.cuh).
#include "gpu/kernels.cuh"
#include "variants/wide/wide.h"

OCTBENCH_GPU_RENDERER(WideTraversal)
