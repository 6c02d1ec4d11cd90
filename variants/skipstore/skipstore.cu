// GPU kernels of the skip-storing stack renderer (harness/gpu/kernels.cuh).
#include "harness/gpu/kernels.cuh"
#include "variants/skipstore/skipstore.h"

OCTBENCH_GPU_RENDERER(SkipStoreTraversal)
