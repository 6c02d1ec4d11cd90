// Which GPU is here and whether this build can use it: gpuAvailable (a
// device, a context, and kernel code for its architecture; issue 27) and
// deviceInfo (the properties results record). Runtime API only.
#include "harness/gpu/gpu_render.h"

#include "gpu/cuda_check.h"
#include "gpu/kernels.h"
#include "variants/variants.h"

#include <string>

namespace oct {

namespace {

// CMAKE_CUDA_ARCHITECTURES as built, comma-separated (gpu/CMakeLists.txt).
#ifndef OCTBENCH_CUDA_ARCHS
#define OCTBENCH_CUDA_ARCHS ""
#endif

// The architectures this build has code for, as nvcc names them: "90" (cubin
// and PTX) and "90-real" are sm_90, "90a" sm_90a, "89-virtual" compute_89
// (PTX only); CMake's "all", "all-major" and "native" are named as given.
std::string builtArchitectures() {
    const std::string all = OCTBENCH_CUDA_ARCHS;
    const std::string real = "-real", virt = "-virtual";
    std::string out;
    for (std::size_t start = 0; start < all.size();) {
        std::size_t end = all.find(',', start);
        if (end == std::string::npos) end = all.size();
        std::string a = all.substr(start, end - start);
        start = end + 1;
        if (a.empty()) continue;
        auto strip = [&a](const std::string& suffix) {
            if (a.size() <= suffix.size() || a.compare(a.size() - suffix.size(), suffix.size(), suffix) != 0)
                return false;
            a.resize(a.size() - suffix.size());
            return true;
        };
        std::string name;
        if (a[0] < '0' || a[0] > '9')
            name = "CMAKE_CUDA_ARCHITECTURES=" + a;
        else if (strip(virt))
            name = "compute_" + a + " (PTX)";
        else {
            strip(real);
            name = "sm_" + a;
        }
        out += (out.empty() ? "" : ", ") + name;
    }
    return out.empty() ? "unknown architectures" : out;
}

// Empty where this build has code the current device runs (its own cubin, or
// PTX the driver compiles for it), else the one line that says why not. The
// reference renderer's counting kernel stands for all: every kernel is built
// for the same architectures. Asking for its attributes loads it, so a
// missing image shows here as cudaErrorNoKernelImageForDevice, not at the
// first launch.
std::string kernelImageProblem() {
    const void* fn = withTraversal(kReferenceRenderer, [](auto t) {
        return gpu::RendererKernels<decltype(t)>::function(DeviceSceneView{}, 0, gpu::KernelRole::Counting);
    });
    cudaFuncAttributes a{};
    const cudaError_t e = cudaFuncGetAttributes(&a, fn);
    if (e == cudaSuccess) return {};
    cudaGetLastError();  // clear a non-sticky error
    const std::string error = std::string(cudaGetErrorName(e)) + " (" + cudaGetErrorString(e) + ")";
    int device = 0;
    cudaDeviceProp p{};
    if (cudaGetDevice(&device) != cudaSuccess || cudaGetDeviceProperties(&p, device) != cudaSuccess) {
        cudaGetLastError();
        return "the kernels (built for CUDA " + builtArchitectures() + ") do not load: " + error;
    }
    const int cc = p.major * 10 + p.minor;
    const std::string built = "built for CUDA " + builtArchitectures() + " only; this GPU is " + p.name +
                              " (compute capability " + std::to_string(p.major) + "." + std::to_string(p.minor) +
                              ")";
    const std::string fix = "reconfigure with -DCMAKE_CUDA_ARCHITECTURES=" + std::to_string(cc) +
                            " (or leave it unset on this machine to detect it)";
    if (cc < 70) return built + ": octbench's kernels need compute capability 7.0 or newer";
    if (e == cudaErrorNoKernelImageForDevice || e == cudaErrorInvalidDeviceFunction) return built + ": " + fix;
    if (e == cudaErrorUnsupportedPtxVersion) {
        int driver = 0;
        cudaDriverGetVersion(&driver);
        return built + ", whose driver (CUDA " + std::to_string(driver / 1000) + "." +
               std::to_string(driver % 1000 / 10) + ") cannot compile this nvcc's PTX: " + fix +
               ", or update the driver";
    }
    return built + ": the kernels do not load: " + error;
}

}  // namespace

bool gpuAvailable(std::string* why) {
    int n = 0;
    cudaError_t e = cudaGetDeviceCount(&n);
    if (e == cudaSuccess && n == 0) e = cudaErrorNoDevice;
    if (e == cudaSuccess) e = cudaFree(nullptr);  // creates the context: catches driver mismatches
    if (e != cudaSuccess) {
        if (why) *why = std::string("no usable CUDA device: ") + cudaGetErrorName(e) + " (" + cudaGetErrorString(e) + ")";
        cudaGetLastError();  // clear a non-sticky error
        return false;
    }
    // A GPU this build has no code for (issue 27): refused in one line, so
    // the caller falls back to the CPU as it does without a GPU.
    const std::string problem = kernelImageProblem();
    if (!problem.empty()) {
        if (why) *why = problem;
        return false;
    }
    return true;
}

DeviceInfo deviceInfo() {
    DeviceInfo d;
    int index = 0;
    OCT_CUDA_CHECK(cudaGetDevice(&index));
    cudaDeviceProp p{};
    OCT_CUDA_CHECK(cudaGetDeviceProperties(&p, index));
    d.name = p.name;
    d.ccMajor = p.major;
    d.ccMinor = p.minor;
    d.smCount = p.multiProcessorCount;
    int khz = 0;
    OCT_CUDA_CHECK(cudaDeviceGetAttribute(&khz, cudaDevAttrClockRate, index));
    d.smClockMHz = khz / 1000;
    OCT_CUDA_CHECK(cudaDeviceGetAttribute(&khz, cudaDevAttrMemoryClockRate, index));
    d.memClockMHz = khz / 1000;
    d.memBusBits = p.memoryBusWidth;
    d.totalBytes = p.totalGlobalMem;
    d.l2Bytes = p.l2CacheSize;
    OCT_CUDA_CHECK(cudaDriverGetVersion(&d.driverVersion));
    OCT_CUDA_CHECK(cudaRuntimeGetVersion(&d.runtimeVersion));
    char bus[32] = {};
    OCT_CUDA_CHECK(cudaDeviceGetPCIBusId(bus, sizeof bus, index));
    d.pciBusId = bus;
    return d;
}

}  // namespace oct
