// GPU kernels of the parent-storing stack renderer (harness/gpu/kernels.cuh).
#include "harness/gpu/kernels.cuh"
#include "variants/parentstore/parentstore.h"

OCTBENCH_GPU_RENDERER(ParentStoreTraversal)
