// Every CUDA runtime call goes through OCT_CUDA_CHECK: a failure throws
// GpuError naming the file:line, the expression and the runtime's message,
// so a failed run on a remote GPU host says exactly what went wrong.
#pragma once

#include "gpu/error.h"

#include <cuda_runtime.h>

#include <string>

namespace oct::gpu {

[[noreturn]] inline void throwCudaError(cudaError_t e, const char* expr, const char* file, int line) {
    throw GpuError(std::string(file) + ":" + std::to_string(line) + ": " + expr + " failed: " + cudaGetErrorName(e) +
                   " (" + cudaGetErrorString(e) + ")");
}

}  // namespace oct::gpu

#define OCT_CUDA_CHECK(expr)                                                                   \
    do {                                                                                       \
        cudaError_t octCudaErr_ = (expr);                                                      \
        if (octCudaErr_ != cudaSuccess) ::oct::gpu::throwCudaError(octCudaErr_, #expr, __FILE__, __LINE__); \
    } while (0)

namespace oct::gpu {

// A CUDA event owned for its scope (timing a launch: record two, then elapsedMs).
struct CudaEvent {
    cudaEvent_t e = nullptr;
    CudaEvent() { OCT_CUDA_CHECK(cudaEventCreate(&e)); }
    ~CudaEvent() { cudaEventDestroy(e); }
    CudaEvent(const CudaEvent&) = delete;
    CudaEvent& operator=(const CudaEvent&) = delete;
};

inline float elapsedMs(const CudaEvent& a, const CudaEvent& b) {
    float ms = 0;
    OCT_CUDA_CHECK(cudaEventElapsedTime(&ms, a.e, b.e));
    return ms;
}

}  // namespace oct::gpu
