// The GPU seam of a build without CUDA kernels (harness/backend.h).
#include "harness/backend.h"

namespace oct {

bool gpuUsable(std::string* why) {
    if (why) *why = "this build has no CUDA kernels (nvcc was not found)";
    return false;
}

std::string gpuRefusal(const std::string&) {
    return "gpu: this build has no CUDA kernels (nvcc was not found); use cpu or auto";
}

bool gpuRegisterCapCompiled(int cap) { return cap == 0; }

std::vector<std::pair<std::string, std::string>> gpuProvenance() {
    return {{"gpu", "none: this build has no CUDA kernels"}};
}

std::unique_ptr<GpuSession> GpuSession::open(const PreparedVolume&, Placement) {
    throw GpuError("this build has no CUDA kernels");
}

}  // namespace oct
