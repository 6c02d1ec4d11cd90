// Uploads a prepared volume and its octree to the device in the requested
// placement (thesis 5.2.1: tree in a 2D CUDA array texture, or linear memory;
// volume in a 3D texture or global memory).
#include "harness/gpu/device_scene.h"

#include "harness/gpu/cuda_check.h"

#include <cstdio>

namespace oct {

namespace {

constexpr double kMiB = 1024.0 * 1024.0;
// Kept free beyond the scene: output image, counters, the runtime's own use
// and array padding, which the runtime does not report before allocating.
constexpr uint64_t kHeadroomBytes = uint64_t(256) << 20;

std::string mib(uint64_t b) {
    char s[32];
    std::snprintf(s, sizeof s, "%.1f MiB", double(b) / kMiB);
    return s;
}

cudaChannelFormatDesc voxelChannel(VoxelType t) {
    switch (t) {
        case VoxelType::U8: return cudaCreateChannelDesc<unsigned char>();
        case VoxelType::I16: return cudaCreateChannelDesc<short>();
        case VoxelType::U16: return cudaCreateChannelDesc<unsigned short>();
        case VoxelType::F32: return cudaCreateChannelDesc<float>();
    }
    throw GpuError("unknown voxel type");
}

// One texel per node: (min, max) as a 2-vector (accessors.cuh, NodeTexel).
cudaChannelFormatDesc nodeChannel(VoxelType t) {
    switch (t) {
        case VoxelType::U8: return cudaCreateChannelDesc<uchar2>();
        case VoxelType::I16: return cudaCreateChannelDesc<short2>();
        case VoxelType::U16: return cudaCreateChannelDesc<ushort2>();
        case VoxelType::F32: return cudaCreateChannelDesc<float2>();
    }
    throw GpuError("unknown voxel type");
}

// Point sampling, unnormalised coordinates, values as stored: the accessors
// read exactly the voxel and node values the CPU reads.
cudaTextureObject_t makeTexture(cudaArray_t a) {
    cudaResourceDesc res{};
    res.resType = cudaResourceTypeArray;
    res.res.array.array = a;
    cudaTextureDesc tex{};
    for (auto& m : tex.addressMode) m = cudaAddressModeClamp;
    tex.filterMode = cudaFilterModePoint;
    tex.readMode = cudaReadModeElementType;
    tex.normalizedCoords = 0;
    cudaTextureObject_t t = 0;
    OCT_CUDA_CHECK(cudaCreateTextureObject(&t, &res, &tex, nullptr));
    return t;
}

}  // namespace

DeviceScene::Impl::~Impl() {
    // Destructors must not throw: report and go on freeing.
    auto check = [](cudaError_t e, const char* what) {
        if (e != cudaSuccess) std::fprintf(stderr, "octbench: DeviceScene: %s: %s\n", what, cudaGetErrorString(e));
    };
    if (stream) check(cudaStreamSynchronize(stream), "cudaStreamSynchronize");
    if (volumeTex) check(cudaDestroyTextureObject(volumeTex), "cudaDestroyTextureObject");
    if (nodesTex) check(cudaDestroyTextureObject(nodesTex), "cudaDestroyTextureObject");
    if (volumeArray) check(cudaFreeArray(volumeArray), "cudaFreeArray");
    if (nodesArray) check(cudaFreeArray(nodesArray), "cudaFreeArray");
    if (volumeGlobal) check(cudaFree(volumeGlobal), "cudaFree");
    if (nodesLinear) check(cudaFree(nodesLinear), "cudaFree");
    if (stream) check(cudaStreamDestroy(stream), "cudaStreamDestroy");
}

DeviceScene::DeviceScene(const PreparedVolume& pv, Placement placement) : mImpl(std::make_unique<Impl>()) {
    Impl& s = *mImpl;
    const HostVolume& v = pv.volume();
    OCT_CUDA_CHECK(cudaGetDevice(&s.device));
    s.type = v.type;
    s.dims = {int(v.dims[0]), int(v.dims[1]), int(v.dims[2])};
    s.spacing = {float(v.spacing[0]), float(v.spacing[1]), float(v.spacing[2])};
    s.layout = pv.layout();
    s.placement = placement;

    const uint64_t vb = voxelBytes(v.type);
    const uint64_t nodes = s.layout.nodeCount();
    const uint64_t width2D = s.layout.width2D;
    const uint64_t height2D = (nodes + width2D - 1) / width2D;
    s.volumeBytes = v.byteSize();
    s.treeBytes = placement.tree == TreePlacement::Texture2D ? width2D * height2D * 2 * vb : nodes * 2 * vb;

    // Limits first, so a refusal costs no allocation.
    cudaDeviceProp prop{};
    OCT_CUDA_CHECK(cudaGetDeviceProperties(&prop, s.device));
    if (placement.volume == VolumePlacement::Texture3D &&
        (s.dims.x > prop.maxTexture3D[0] || s.dims.y > prop.maxTexture3D[1] || s.dims.z > prop.maxTexture3D[2]))
        throw GpuError(v.source + ": " + std::to_string(s.dims.x) + "x" + std::to_string(s.dims.y) + "x" +
                       std::to_string(s.dims.z) + " exceeds the device's 3D texture limit " +
                       std::to_string(prop.maxTexture3D[0]) + "x" + std::to_string(prop.maxTexture3D[1]) + "x" +
                       std::to_string(prop.maxTexture3D[2]) + "; use the global volume placement");
    if (placement.tree == TreePlacement::Texture2D &&
        (width2D > uint64_t(prop.maxTexture2D[0]) || height2D > uint64_t(prop.maxTexture2D[1])))
        throw GpuError(v.source + ": the octree's 2D texture (" + std::to_string(width2D) + "x" +
                       std::to_string(height2D) + " nodes, " + std::to_string(s.layout.macroLevels) +
                       "-level macro cells) exceeds the device's 2D texture limit " +
                       std::to_string(prop.maxTexture2D[0]) + "x" + std::to_string(prop.maxTexture2D[1]) +
                       "; use larger macro cells or the linear tree placement");
    size_t freeBytes = 0, totalBytes = 0;
    OCT_CUDA_CHECK(cudaMemGetInfo(&freeBytes, &totalBytes));
    if (s.volumeBytes + s.treeBytes + kHeadroomBytes > freeBytes)
        throw GpuError(v.source + ": volume and octree need " + mib(s.volumeBytes + s.treeBytes) + " (volume " +
                       mib(s.volumeBytes) + ", octree " + mib(s.treeBytes) + ") plus " + mib(kHeadroomBytes) +
                       " headroom, device has " + mib(freeBytes) + " free of " + mib(totalBytes));

    OCT_CUDA_CHECK(cudaStreamCreateWithFlags(&s.stream, cudaStreamNonBlocking));

    if (placement.volume == VolumePlacement::Texture3D) {
        cudaChannelFormatDesc ch = voxelChannel(v.type);
        cudaExtent ext = make_cudaExtent(size_t(s.dims.x), size_t(s.dims.y), size_t(s.dims.z));
        OCT_CUDA_CHECK(cudaMalloc3DArray(&s.volumeArray, &ch, ext));
        cudaMemcpy3DParms cp{};
        cp.srcPtr = make_cudaPitchedPtr(const_cast<uint8_t*>(v.data.data()), size_t(s.dims.x) * vb, size_t(s.dims.x),
                                        size_t(s.dims.y));
        cp.dstArray = s.volumeArray;
        cp.extent = ext;
        cp.kind = cudaMemcpyHostToDevice;
        OCT_CUDA_CHECK(cudaMemcpy3D(&cp));
        s.volumeTex = makeTexture(s.volumeArray);
    } else {
        OCT_CUDA_CHECK(cudaMalloc(&s.volumeGlobal, s.volumeBytes));
        OCT_CUDA_CHECK(cudaMemcpy(s.volumeGlobal, v.data.data(), s.volumeBytes, cudaMemcpyHostToDevice));
    }

    const auto* src = static_cast<const uint8_t*>(pv.octreeNodes());
    const uint64_t nodeBytes = 2 * vb;
    if (placement.tree == TreePlacement::Texture2D) {
        cudaChannelFormatDesc ch = nodeChannel(v.type);
        OCT_CUDA_CHECK(cudaMallocArray(&s.nodesArray, &ch, size_t(width2D), size_t(height2D)));
        // Full rows, then the partial last row; the texels after the last
        // node are never read (every index2D is of a node < nodeCount).
        const uint64_t fullRows = nodes / width2D, rest = nodes % width2D, pitch = width2D * nodeBytes;
        if (fullRows)
            OCT_CUDA_CHECK(cudaMemcpy2DToArray(s.nodesArray, 0, 0, src, size_t(pitch), size_t(pitch),
                                               size_t(fullRows), cudaMemcpyHostToDevice));
        if (rest)
            OCT_CUDA_CHECK(cudaMemcpy2DToArray(s.nodesArray, 0, size_t(fullRows), src + fullRows * pitch,
                                               size_t(rest * nodeBytes), size_t(rest * nodeBytes), 1,
                                               cudaMemcpyHostToDevice));
        s.nodesTex = makeTexture(s.nodesArray);
    } else {
        OCT_CUDA_CHECK(cudaMalloc(&s.nodesLinear, s.treeBytes));
        OCT_CUDA_CHECK(cudaMemcpy(s.nodesLinear, src, s.treeBytes, cudaMemcpyHostToDevice));
    }
}

DeviceScene::~DeviceScene() = default;

Placement DeviceScene::placement() const { return mImpl->placement; }
VoxelType DeviceScene::voxelType() const { return mImpl->type; }
const OctreeLayout& DeviceScene::layout() const { return mImpl->layout; }
uint64_t DeviceScene::volumeBytes() const { return mImpl->volumeBytes; }
uint64_t DeviceScene::treeBytes() const { return mImpl->treeBytes; }

const char* placementName(VolumePlacement p) { return p == VolumePlacement::Texture3D ? "tex3d" : "global"; }
const char* placementName(TreePlacement p) { return p == TreePlacement::Texture2D ? "tex2d" : "linear"; }
std::string placementLabel(Placement p) {
    return std::string(placementName(p.volume)) + "-" + placementName(p.tree);
}
bool parsePlacement(const std::string& s, Placement& out) {
    for (VolumePlacement v : {VolumePlacement::Texture3D, VolumePlacement::Global})
        for (TreePlacement t : {TreePlacement::Texture2D, TreePlacement::Linear})
            if (s == placementLabel({v, t})) {
                out = {v, t};
                return true;
            }
    return false;
}

}  // namespace oct
