// GPU kernels of the esvo renderer (gpu/kernels.cuh).
#include "gpu/kernels.cuh"
#include "variants/esvo/esvo.h"

OCTBENCH_GPU_RENDERER(EsvoTraversal)
