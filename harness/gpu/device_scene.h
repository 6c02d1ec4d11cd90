// DeviceScene's CUDA resources: the plain-data view the kernels read
// (gpu/scene_view.h) and what owns the memory behind it. Host code; needs
// <cuda_runtime.h>.
#pragma once

#include "gpu/scene_view.h"
#include "harness/gpu/gpu_render.h"

#include <cuda_runtime.h>

namespace oct {

struct DeviceScene::Impl {
    int device = 0;
    DeviceSceneView view;           // handed to every launch
    cudaStream_t stream = nullptr;  // every launch on this scene
    unsigned* work = nullptr;       // the persistent schedule's tile counter (2 unsigneds, kept zero between launches)

    // Owned memory behind view's handles.
    void* volumeGlobal = nullptr;
    cudaArray_t volumeArray = nullptr;
    void* nodesLinear = nullptr;
    cudaArray_t nodesArray = nullptr;

    // The occupancy masks of one isovalue at a time (DeviceScene::cellMask),
    // rebuilt when another is asked for: a cache behind a const scene.
    mutable uint64_t* maskWords = nullptr;
    mutable bool maskBuilt = false;
    mutable CellMaskBuild mask;

    // The beam's starts of the frame being rendered (gpu/beam.cu), grown to
    // the largest frame's tiles; written by each frame's pre-pass on `stream`.
    mutable float* beamStarts = nullptr;
    mutable std::size_t beamCapacity = 0;

    uint64_t volumeBytes = 0, treeBytes = 0;
    double uploadMs = 0;  // the constructor's wall time: allocations, copies, texture objects

    ~Impl();  // waits for `stream`, then frees; never throws
};

}  // namespace oct
