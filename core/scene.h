// The one recipe for a Scene, on the CPU and on the GPU alike: the volume and
// tree accessors, the orbit camera framed on that volume, the render
// parameters. The camera depends only on the volume's dims and spacing
// (halfExtent), so a texture-backed volume frames exactly as VolumeView does.
#pragma once

#include "core/camera.h"
#include "core/render.h"

namespace oct {

// Spec: the kernel's compile-time spec (core/spec.h), generic unless given.
template <typename Spec = GenericSpec, typename Vol, typename Tree>
Scene<Vol, Tree, Spec> makeScene(const Vol& volume, const Tree& tree, const CameraParams& camera, int width,
                                 int height, const RenderParams& params) {
    return Scene<Vol, Tree, Spec>{volume, tree, orbitCamera(volume.halfExtent(), camera, width, height), params};
}

}  // namespace oct
