// The host side of a renderer's kernels (gpu/kernels.h): which kernel of
// gpu/kernels.cuh a role, register cap, spec and the scene's accessors name
// (RendererKernels::function), and one frame's launch (::launch). Included
// at the end of gpu/kernels.cuh, so OCTBENCH_GPU_RENDERER instantiates it
// with the kernels.
#pragma once

#include "gpu/kernels.cuh"

namespace oct::gpu {

template <typename Traversal, typename SceneT, int Cap>
const void* timedKernel() {
    if constexpr (Cap == 0)
        return reinterpret_cast<const void*>(&renderKernel<Traversal, SceneT, false>);
    else
        return reinterpret_cast<const void*>(&renderKernelCapped<Traversal, SceneT, Cap>);
}

// Calls f(volume, tree) with the accessors of s's voxel type and placement:
// the template axes of the kernels besides the traversal.
template <typename F>
void withAccessors(const DeviceSceneView& s, F&& f) {
    withVoxelType(s.type, [&](auto tag) {
        using V = decltype(tag);
        auto withTree = [&](auto vol) {
            if (s.placement.tree == TreePlacement::Texture2D)
                f(vol, TexOctreeView<V>{s.layout, s.nodesTex});
            else
                f(vol, OctreeView<V>{s.layout, static_cast<const MinMax<V>*>(s.nodesLinear)});
        };
        if (s.placement.volume == VolumePlacement::Texture3D) {
            TexVolumeView<V> v;
            v.tex = s.volumeTex;
            v.dims = s.dims;
            v.spacing = s.spacing;
            withTree(v);
        } else {
            VolumeView<V> v;
            v.data = static_cast<const V*>(s.volumeGlobal);
            v.dims = s.dims;
            v.spacing = s.spacing;
            withTree(v);
        }
    });
}

// The accessors with cooperative kernels (renderKernelCoop): the default
// placement, every voxel type.
template <typename Vol, typename Tree>
constexpr bool kCoopAccessors = false;
template <typename V>
constexpr bool kCoopAccessors<TexVolumeView<V>, TexOctreeView<V>> = true;

template <typename Traversal, typename SceneT, std::size_t... I>
const void* kernelFor(int maxRegisters, KernelRole role, std::index_sequence<I...>) {
    if (role == KernelRole::Counting) return reinterpret_cast<const void*>(&renderKernel<Traversal, SceneT, true>);
    if (role == KernelRole::Persistent) {
        if (maxRegisters != 0) throw GpuError("the persistent schedule runs uncapped kernels only (--reg-cap 0)");
        return reinterpret_cast<const void*>(&renderKernelPersistent<Traversal, SceneT>);
    }
    if (role == KernelRole::Coop) {
        if (maxRegisters != 0) throw GpuError("cooperative slow rays run uncapped kernels only (--reg-cap 0)");
        if constexpr (kCooperative<Traversal> && kCoopAccessors<decltype(SceneT::volume), decltype(SceneT::octree)>)
            return reinterpret_cast<const void*>(&renderKernelCoop<Traversal, SceneT>);
        else if constexpr (kCooperative<Traversal>)
            throw GpuError("cooperative kernels are compiled for the default placement (tex3d-tex2d) only");
        else
            throw GpuError(std::string(Traversal::kName) + " walks no macro cells: it has no cooperative kernel");
    }
    const void* fn = nullptr;
    ((maxRegisters == kRegisterCaps[I] ? (fn = timedKernel<Traversal, SceneT, kRegisterCaps[I]>()) : nullptr), ...);
    if (!fn) {
        std::string have;
        for (int c : kRegisterCaps) have += (have.empty() ? "" : ", ") + std::to_string(c);
        throw GpuError("register cap " + std::to_string(maxRegisters) + " is not compiled (have " + have +
                       "; see OCTBENCH_REGISTER_CAPS)");
    }
    return fn;
}

// The scene of one frame: its explicit camera, else the orbit camera by the
// CPU's recipe (core/scene.h).
template <typename Spec, typename Vol, typename Tree>
Scene<Vol, Tree, Spec> frameScene(const Vol& volume, const Tree& tree, const FrameSpec& frame) {
    if (frame.explicitCamera) return Scene<Vol, Tree, Spec>{volume, tree, *frame.explicitCamera, frame.render};
    return makeScene<Spec>(volume, tree, frame.camera, frame.width, frame.height, frame.render);
}

template <typename Traversal, typename SceneT>
const void* kernelFor(int maxRegisters, KernelRole role) {
    if constexpr (!SceneT::Spec::kGeneric) {  // a curated spec: its timed kernels only
        if (role == KernelRole::Counting || role == KernelRole::Coop || maxRegisters != 0)
            throw GpuError("specialised kernels take no --reg-cap, never count and are not cooperative (core/spec.h)");
        if (role == KernelRole::Persistent)
            return reinterpret_cast<const void*>(&renderKernelPersistentSpec<Traversal, SceneT>);
        return reinterpret_cast<const void*>(&renderKernelCapped<Traversal, SceneT, kSpecMaxRegisters>);
    } else {
        return kernelFor<Traversal, SceneT>(maxRegisters, role, std::make_index_sequence<std::size(kRegisterCaps)>{});
    }
}

// The accessors with curated specs (core/spec.h): the default placement, the
// voxel types kSpecVoxel names.
template <typename Vol, typename Tree>
constexpr bool kSpecialisable = false;
template <typename V>
constexpr bool kSpecialisable<TexVolumeView<V>, TexOctreeView<V>> = kSpecVoxel<V>;

// Calls f(Spec{}) with the curated spec `key` names where these accessors
// have it, else with GenericSpec; the counting and cooperative kernels are
// always generic.
template <typename Vol, typename Tree, typename F>
void withSpec(const SpecKey& key, KernelRole role, F&& f) {
    if constexpr (kSpecialisable<Vol, Tree>)
        if (role != KernelRole::Counting && role != KernelRole::Coop && !(key == specKey<GenericSpec>()) &&
            withCuratedSpec<false>(key, f))
            return;
    f(GenericSpec{});
}

template <typename Traversal>
const void* RendererKernels<Traversal>::function(const DeviceSceneView& s, int maxRegisters, KernelRole role,
                                                 const SpecKey& spec) {
    const void* fn = nullptr;
    withAccessors(s, [&](auto vol, auto tree) {
        using Vol = decltype(vol);
        using Tree = decltype(tree);
        withSpec<Vol, Tree>(spec, role, [&](auto sp) {
            fn = kernelFor<Traversal, Scene<Vol, Tree, decltype(sp)>>(maxRegisters, role);
        });
    });
    return fn;
}

template <typename Traversal>
void RendererKernels<Traversal>::launch(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame,
                                        dim3 block, int maxRegisters, float4* out, unsigned long long* counters,
                                        unsigned* work, TileTime* times) {
    const KernelRole role = counters != nullptr ? KernelRole::Counting
                            : work != nullptr   ? KernelRole::Persistent
                            : frame.coopBudget >= 0 ? KernelRole::Coop
                                                    : KernelRole::Timed;
    withAccessors(s, [&](auto vol, auto tree) {
      withSpec<decltype(vol), decltype(tree)>(frame.spec, role, [&](auto sp) {
        auto scene = frameScene<decltype(sp)>(vol, tree, frame);
        const void* fn = kernelFor<Traversal, decltype(scene)>(maxRegisters, role);
        if (role == KernelRole::Persistent) {
            // One block of block.x * block.y threads (whole warps) per slot the
            // SMs can hold at once.
            const int threads = int(block.x * block.y);
            int device = 0, sms = 0, perSm = 0;
            OCT_CUDA_CHECK(cudaGetDevice(&device));
            OCT_CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
            OCT_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, fn, threads, 0));
            WarpTimeline timeline{times};
            void* args[] = {&scene, &out, &work, &timeline};
            OCT_CUDA_CHECK(cudaLaunchKernel(fn, dim3(unsigned(sms * std::max(perSm, 1))), dim3(unsigned(threads)), args,
                                            0, stream));
            return;
        }
        dim3 grid(unsigned((frame.width + int(block.x) - 1) / int(block.x)),
                  unsigned((frame.height + int(block.y) - 1) / int(block.y)));
        // Spread lanes (renderThread): the grid covers width * height threads
        // in whole warps, so it has at least ceil(width * height / 32) warps.
        unsigned spreadWarps = 0;
        if (frame.spreadLanes && role != KernelRole::Counting) {
            const unsigned long long pixels = (unsigned long long)frame.width * (unsigned long long)frame.height;
            if (pixels > kMaxSpreadPixels)
                throw GpuError("spread lanes take frames of at most 2^31 pixels, not " + std::to_string(pixels));
            spreadWarps = spreadWarpCount(unsigned(pixels));
        }
        if (role == KernelRole::Coop) {
            unsigned budget = unsigned(frame.coopBudget);
            WarpTimeline timeline{times};
            void* args[] = {&scene, &out, &timeline, &spreadWarps, &budget};
            OCT_CUDA_CHECK(cudaLaunchKernel(fn, grid, block, args, 0, stream));
            return;
        }
        WarpTimeline timeline{times};
        void* args[] = {&scene, &out, &counters, &timeline, &spreadWarps};
        OCT_CUDA_CHECK(cudaLaunchKernel(fn, grid, block, args, 0, stream));
      });
    });
}

}  // namespace oct::gpu
