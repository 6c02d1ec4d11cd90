// GPU kernels of the stackless renderer (harness/gpu/kernels.cuh).
#include "harness/gpu/kernels.cuh"
#include "variants/stackless/stackless.h"

OCTBENCH_GPU_RENDERER(StacklessTraversal)
