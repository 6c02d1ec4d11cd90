// Uploads a prepared volume and its octree to the device in the requested
// placement (thesis 5.2.1: tree in a 2D CUDA array texture, or linear memory;
// volume in a 3D texture or global memory).
#include "harness/gpu/device_scene.h"

#include "gpu/accessors.cuh"  // NodeTexelT
#include "gpu/cuda_check.h"
#include "gpu/kernels.h"

#include <chrono>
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
    return withVoxelType(t, [](auto tag) { return cudaCreateChannelDesc<decltype(tag)>(); });
}

// One texel per node: (min, max) as a 2-vector (accessors.cuh, NodeTexel).
cudaChannelFormatDesc nodeChannel(VoxelType t) {
    return withVoxelType(t, [](auto tag) { return cudaCreateChannelDesc<NodeTexelT<decltype(tag)>>(); });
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
    if (view.volumeTex) check(cudaDestroyTextureObject(view.volumeTex), "cudaDestroyTextureObject");
    if (view.nodesTex) check(cudaDestroyTextureObject(view.nodesTex), "cudaDestroyTextureObject");
    if (volumeArray) check(cudaFreeArray(volumeArray), "cudaFreeArray");
    if (nodesArray) check(cudaFreeArray(nodesArray), "cudaFreeArray");
    if (volumeGlobal) check(cudaFree(volumeGlobal), "cudaFree");
    if (nodesLinear) check(cudaFree(nodesLinear), "cudaFree");
    if (work) check(cudaFree(work), "cudaFree");
    if (maskWords) check(cudaFree(maskWords), "cudaFree");
    if (beamStarts) check(cudaFree(beamStarts), "cudaFree");
    if (stream) check(cudaStreamDestroy(stream), "cudaStreamDestroy");
}

DeviceScene::DeviceScene(const PreparedVolume& pv, Placement placement) : mImpl(std::make_unique<Impl>()) {
    const auto t0 = std::chrono::steady_clock::now();
    Impl& s = *mImpl;
    DeviceSceneView& view = s.view;
    const HostVolume& v = pv.volume();
    OCT_CUDA_CHECK(cudaGetDevice(&s.device));
    view.type = v.type;
    view.dims = {int(v.dims[0]), int(v.dims[1]), int(v.dims[2])};
    view.spacing = {float(v.spacing[0]), float(v.spacing[1]), float(v.spacing[2])};
    view.layout = pv.layout();
    view.placement = placement;

    const uint64_t vb = voxelBytes(v.type);
    const uint64_t nodes = view.layout.nodeCount();
    const uint64_t width2D = view.layout.width2D;
    const uint64_t height2D = (nodes + width2D - 1) / width2D;
    s.volumeBytes = v.byteSize();
    s.treeBytes = placement.tree == TreePlacement::Texture2D ? width2D * height2D * 2 * vb : nodes * 2 * vb;

    // Limits first, so a refusal costs no allocation.
    cudaDeviceProp prop{};
    OCT_CUDA_CHECK(cudaGetDeviceProperties(&prop, s.device));
    if (placement.volume == VolumePlacement::Texture3D &&
        (view.dims.x > prop.maxTexture3D[0] || view.dims.y > prop.maxTexture3D[1] || view.dims.z > prop.maxTexture3D[2]))
        throw GpuError(v.source + ": " + std::to_string(view.dims.x) + "x" + std::to_string(view.dims.y) + "x" +
                       std::to_string(view.dims.z) + " exceeds the device's 3D texture limit " +
                       std::to_string(prop.maxTexture3D[0]) + "x" + std::to_string(prop.maxTexture3D[1]) + "x" +
                       std::to_string(prop.maxTexture3D[2]) + "; use the global volume placement");
    if (placement.tree == TreePlacement::Texture2D &&
        (width2D > uint64_t(prop.maxTexture2D[0]) || height2D > uint64_t(prop.maxTexture2D[1])))
        throw GpuError(v.source + ": the octree's 2D texture (" + std::to_string(width2D) + "x" +
                       std::to_string(height2D) + " nodes, " + std::to_string(view.layout.macroLevels) +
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
        cudaExtent ext = make_cudaExtent(size_t(view.dims.x), size_t(view.dims.y), size_t(view.dims.z));
        OCT_CUDA_CHECK(cudaMalloc3DArray(&s.volumeArray, &ch, ext));
        cudaMemcpy3DParms cp{};
        cp.srcPtr = make_cudaPitchedPtr(const_cast<uint8_t*>(v.data.data()), size_t(view.dims.x) * vb, size_t(view.dims.x),
                                        size_t(view.dims.y));
        cp.dstArray = s.volumeArray;
        cp.extent = ext;
        cp.kind = cudaMemcpyHostToDevice;
        OCT_CUDA_CHECK(cudaMemcpy3D(&cp));
        view.volumeTex = makeTexture(s.volumeArray);
    } else {
        OCT_CUDA_CHECK(cudaMalloc(&s.volumeGlobal, s.volumeBytes));
        OCT_CUDA_CHECK(cudaMemcpy(s.volumeGlobal, v.data.data(), s.volumeBytes, cudaMemcpyHostToDevice));
        view.volumeGlobal = s.volumeGlobal;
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
        view.nodesTex = makeTexture(s.nodesArray);
    } else {
        OCT_CUDA_CHECK(cudaMalloc(&s.nodesLinear, s.treeBytes));
        OCT_CUDA_CHECK(cudaMemcpy(s.nodesLinear, src, s.treeBytes, cudaMemcpyHostToDevice));
        view.nodesLinear = s.nodesLinear;
    }
    OCT_CUDA_CHECK(cudaMalloc(&s.work, 2 * sizeof(unsigned)));
    OCT_CUDA_CHECK(cudaMemset(s.work, 0, 2 * sizeof(unsigned)));
    OCT_CUDA_CHECK(cudaDeviceSynchronize());
    s.uploadMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

DeviceScene::~DeviceScene() = default;

Placement DeviceScene::placement() const { return mImpl->view.placement; }
const OctreeLayout& DeviceScene::layout() const { return mImpl->view.layout; }
uint64_t DeviceScene::volumeBytes() const { return mImpl->volumeBytes; }
uint64_t DeviceScene::treeBytes() const { return mImpl->treeBytes; }
double DeviceScene::uploadMs() const { return mImpl->uploadMs; }

CellMaskBuild DeviceScene::lastCellMask() const { return mImpl->maskBuilt ? mImpl->mask : CellMaskBuild{}; }

CellMaskBuild DeviceScene::cellMask(float iso) const {
    Impl& s = *mImpl;
    if (s.maskBuilt && cellMaskKey(iso) == cellMaskKey(s.mask.iso)) return s.mask;
    const Int3 cells{s.view.dims.x - 1, s.view.dims.y - 1, s.view.dims.z - 1};
    const uint64_t words = cellMaskLevels(cells).totalWords, bytes = words * sizeof(uint64_t);
    OCT_CUDA_CHECK(cudaSetDevice(s.device));
    if (!s.maskWords) {
        size_t freeBytes = 0, totalBytes = 0;
        OCT_CUDA_CHECK(cudaMemGetInfo(&freeBytes, &totalBytes));
        if (bytes + kHeadroomBytes > freeBytes)
            throw GpuError("occupancy masks need " + mib(bytes) + " plus " + mib(kHeadroomBytes) +
                           " headroom, device has " + mib(freeBytes) + " free of " + mib(totalBytes) +
                           "; render with --cell-masks off (wide always reads them)");
        OCT_CUDA_CHECK(cudaMalloc(&s.maskWords, bytes));
    }
    gpu::CudaEvent start, stop;
    OCT_CUDA_CHECK(cudaEventRecord(start.e, s.stream));
    gpu::launchCellMask(s.view, s.stream, iso, s.maskWords);
    OCT_CUDA_CHECK(cudaEventRecord(stop.e, s.stream));
    OCT_CUDA_CHECK(cudaEventSynchronize(stop.e));
    s.mask = {makeCellMaskView(s.maskWords, cells), iso, bytes, double(gpu::elapsedMs(start, stop))};
    s.maskBuilt = true;
    return s.mask;
}

}  // namespace oct
