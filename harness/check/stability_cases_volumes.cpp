// Stability cases about cameras, volume shapes and data (issue #12, "Stiff
// and extreme cases"): near, far, wide and narrow cameras; slabs, prime dims,
// anisotropic spacing, the deepest tree; isovalues at the data's extremes,
// plateaus, checkerboards; 16-bit limits, huge, denormal, NaN and Inf floats.
#include "harness/check/stability_cases.h"

#include <limits>

namespace oct::stability {
namespace detail {

namespace {

// Very near cameras: just outside the bounding sphere and with the eye inside
// the volume (inside the surface, too); and wide (170 degrees) and narrow
// (1e-3 degree at the default distance) fields of view.
void nearCamerasWideAndNarrowFov(CaseBuilder& b) {
    VolumePtr vol = b.add(blob());
    float radius = length(halfExtentOf(*vol));
    for (float dist : {1.05f * radius, 0.6f * radius, 0.2f * radius})
        b.image(vol, kBlobIso, CameraParams{30.0f, 60.0f, dist, 10.0f}, 16, 16, "near distance " + num(dist));
    b.image(vol, kBlobIso, CameraParams{75.0f, 170.0f, 0.0f, -15.0f}, 16, 16, "fov 170");
    float defaultDist = radius / (0.8f * std::sin(0.5f * 45.0f * kPi / 180.0f));
    b.image(vol, kBlobIso, CameraParams{75.0f, 1e-3f, defaultDist, -15.0f}, 16, 16, "fov 1e-3");
}

// Very far cameras: the eye 1e6 volume widths away, the field of view
// narrowed so the volume still fills the frame (auto distance at fov 4e-5
// degrees), so o + t d is ~1e7 cells: one float ulp of the origin is ~1
// cell. Double rays here; float rays are the known failure below.
void farCameraDouble(CaseBuilder& b) {
    VolumePtr vol = b.add(blob());
    b.image(vol, kBlobIso, CameraParams{30.0f, 4e-5f, 0.0f, 10.0f}, 12, 12, "far px");
}
void farCameraFloat(CaseBuilder& b) {
    VolumePtr vol = b.add(blob());
    float width = 2 * length(halfExtentOf(*vol));
    b.image(vol, kBlobIso, CameraParams{30.0f, 4e-5f, 0.0f, 10.0f}, 12, 12, "far (auto)");
    b.image(vol, kBlobIso, CameraParams{30.0f, 45.0f, 1e6f * width, 10.0f}, 4, 4, "far 1e6 widths, fov 45");
}

// Slab volumes, 2 voxels thick on two axes (and 2x2x2: one cell, one leaf),
// from several angles and along the axes.
void slabVolumes(CaseBuilder& b) {
    std::mt19937 rng(5);
    for (Int3 dims : {Int3{2, 2, 2}, Int3{2, 37, 2}, Int3{37, 2, 2}, Int3{2, 2, 37}}) {
        VolumePtr vol = b.add(makeVolume<uint8_t>(dims, [&](int, int, int) { return int(rng() % 256); }));
        std::string name = std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z);
        for (float angle : {0.0f, 45.0f, 90.0f, 200.0f})
            b.image(vol, 127.5f, CameraParams{angle, 45.0f, 0.0f, 20.0f}, 16, 16, name + " angle " + num(angle));
        for (int a = 0; a < 3; ++a)
            for (float s : {1.0f, -1.0f}) {
                double c[3] = {0.5, 0.5, 0.5};
                c[a] = s > 0 ? -1.0 : dims[a];
                b.ray(vol, 127.5f, world(vol, c[0], c[1], c[2]), axisDir(a, s, -0.0f, 0.0f), name + " axis");
            }
    }
}

// Prime dimensions (no leaf, node or tree side divides them) and anisotropic
// spacing up to 1:100 (cells 100 times longer on one axis).
void primeDimsAndAnisotropicSpacing(CaseBuilder& b) {
    VolumePtr prime = b.add(smoothU8({13, 17, 11}, 9));
    for (float angle : {10.0f, 100.0f, 250.0f})
        b.image(prime, 150.0f, CameraParams{angle, 45.0f, 0.0f, 30.0f}, 20, 20, "prime 13x17x11");
    for (Vec3<float> sp : {Vec3<float>{1, 100, 1}, Vec3<float>{0.01f, 1, 1}, Vec3<float>{1, 1, 10}}) {
        VolumePtr aniso = b.add(smoothU8({17, 13, 19}, 11, sp));
        for (float angle : {10.0f, 100.0f})
            b.image(aniso, 150.0f, CameraParams{angle, 45.0f, 0.0f, 30.0f}, 20, 20,
                    "spacing " + num(sp.x) + "," + num(sp.y) + "," + num(sp.z));
    }
}

// The deepest tree: 2048 voxels along x with 3-level macro cells gives side
// 2048 and depth 10 = kMaxTreeDepth (the thesis' depth). A full 2048^3 uint8
// volume is 8 GiB; a 2048x3x3 slab has the same tree (the implicit full tree
// of side 2048; 153 M nodes, 306 MB of uint8 min/max) and the same depth on
// every path, with data only where the slab is. Rays along the slab's long
// axis (through ~2000 cells and 500 leaves), across it and oblique.
void deepestTreeThinSlab(CaseBuilder& b) {
    TestVolume<uint8_t> slab = makeVolume<uint8_t>({2048, 3, 3}, [](int x, int y, int z) {
        return std::clamp(int(128 + 100 * std::sin(x * 0.01) + 20 * (y - 1) * (z - 1)), 0, 255);
    });
    b.require(slab.layout().depth == kMaxTreeDepth, "the 2048-wide slab's tree has depth " +
                                                        std::to_string(slab.layout().depth) + ", not " +
                                                        std::to_string(kMaxTreeDepth));
    VolumePtr vol = b.add(std::move(slab));
    for (float iso : {27.5f, 200.0f, 228.0f}) {
        const std::string at = " iso " + num(iso);
        b.ray(vol, iso, world(vol, -3, 1.25, 0.75), {1, 0, -0.0f}, "along x" + at);
        b.ray(vol, iso, world(vol, 2050, 0.5, 1.5), {-1, 0.0f, 0}, "along -x" + at);
        b.ray(vol, iso, world(vol, -3, 1.25, 0.75), {1, 1e-7f, -1e-7f}, "along x, tilted 1e-7" + at);
        b.ray(vol, iso, world(vol, -3, 0.1, 0.2), {1, 0.0009f, 0.0008f}, "along x, tilted 1e-3" + at);
        for (double x : {3.0, 511.5, 1024.0, 1536.25, 2046.9})
            b.ray(vol, iso, world(vol, x, -2, 1.1), {0.01f, 1, 0.3f}, "across at x=" + num(x) + at);
    }
    b.image(vol, 200.0f, CameraParams{90.0f, 45.0f, 0.0f, 5.0f}, 4, 4, "default camera");
}

// Isovalues at the data minimum and maximum (plateaus of clamped values at
// the rim and the core), and exactly equal to voxel values. Float rays at the
// data minimum are iso-at-data-min-float.
void isoAtDataMinMaxAndVoxelValues(CaseBuilder& b) {
    VolumePtr vol = b.add(smoothU8({19, 15, 17}, 4));
    for (float iso : {0.0f, 255.0f, 150.0f, 200.0f})
        for (float angle : {20.0f, 160.0f}) {
            Tolerance t = b.tol;
            t.floatRays = iso != 0.0f;
            b.image(vol, iso, CameraParams{angle, 45.0f, 0.0f, 25.0f}, 16, 16, "iso " + num(iso), t);
        }
}

// Iso = the data minimum (0), float rays: where a ray enters the box through
// a face whose corners are 0 and the field rises behind it, the true first
// point is the entry point itself (f - iso = 0 there, >= 0 everywhere). The
// float segment start clamp(o + tIn d - c, 0, 1) landed up to ~1e-5 cell
// inside the face, where f > 0: a miss (5 pixels at 68a0314); fixed by
// setting p0 exactly on the entry plane (core/render.h).
void isoAtDataMinFloat(CaseBuilder& b) {
    VolumePtr vol = b.add(smoothU8({19, 15, 17}, 4));
    for (float angle : {20.0f, 160.0f})
        b.image(vol, 0.0f, CameraParams{angle, 45.0f, 0.0f, 25.0f}, 16, 16, "iso 0");
}

// A constant volume: at iso = the value every cell is a plateau (f = 0
// throughout: a hit at the box entry); just off it, nothing.
void constantVolume(CaseBuilder& b) {
    VolumePtr vol = b.add(makeVolume<uint8_t>({9, 10, 11}, [](int, int, int) { return 7; }));
    for (float iso : {7.0f, 6.5f, 7.5f})
        b.image(vol, iso, CameraParams{33.0f, 45.0f, 0.0f, 20.0f}, 12, 12, "iso " + num(iso));
    b.ray(vol, 7.0f, world(vol, -1, 3, 3), {1, 0, 0}, "axis");
}

// Integer label volumes (blocks of labels 0..3) with the isovalue equal to a
// label: plateaus where f equals iso over whole cells, entered through faces.
// And checkerboards: saddles in every cell; at iso 1 the surface is the
// isolated voxels of value 1, met only by rays through lattice lines.
void labelVolumesAndCheckerboards(CaseBuilder& b) {
    VolumePtr labels = b.add(makeVolume<uint8_t>({17, 14, 15}, [](int x, int y, int z) {
        return (x / 5 + y / 4 + z / 6) % 4;
    }));
    for (float iso : {1.0f, 2.0f, 1.5f, 3.0f})
        b.image(labels, iso, CameraParams{40.0f, 45.0f, 0.0f, 25.0f}, 16, 16, "labels iso " + num(iso));
    VolumePtr cb = b.add(makeVolume<uint8_t>({9, 8, 7}, [](int x, int y, int z) { return (x + y + z) % 2; }));
    for (float iso : {0.5f, 0.25f, 1.0f, 0.0f})
        b.image(cb, iso, CameraParams{40.0f, 45.0f, 0.0f, 25.0f}, 16, 16, "checkerboard iso " + num(iso));
    for (float iso : {1.0f, 0.0f}) {
        b.ray(cb, iso, world(cb, -1, 2, 3), {1, 0, 0}, "checkerboard lattice line iso " + num(iso));
        b.ray(cb, iso, world(cb, -1, -1, 2), {1, 1, 0}, "checkerboard lattice diagonal iso " + num(iso));
    }
}

// Rays aimed at one plateau: a block of voxels of label 2 (x 3..7, y 3..7,
// z 3..6) in label 0, so the cells inside the block have f = iso over the
// whole cell at iso 2. What a hit on a plateau is (the caster's and
// core/isosurface.h's rule, ../shared/NOTES.md's closed intervals): the first
// point t >= 0 where f - iso is zero or changes sign, here the point where
// the ray enters the closed plateau region -- through a face, along a face
// or edge lying in the ray (f = iso on the whole segment), or at a corner
// alone (f - iso < 0 before it, a touch without a sign change). The same
// rays at iso 1 cross half-way into the block's rim cells; at 1.999 just
// before the plateau; at 2.001 and 2.5 they miss, at 0 they hit at the box
// entry (f = 0 over all the label-0 cells).
void plateauRays(CaseBuilder& b) {
    VolumePtr vol = b.add(makeVolume<uint8_t>({12, 11, 10}, [](int x, int y, int z) {
        return x >= 3 && x <= 7 && y >= 3 && y <= 7 && z >= 3 && z <= 6 ? 2 : 0;
    }));
    struct R {
        double o[3];
        Vec3<float> d;
        const char* what;
    };
    const R rays[] = {
        {{-1, 5, 4.5}, {1, 0, 0}, "axis into a face centre"},
        {{12, 5.5, 4.5}, {-1, 0, 0}, "-axis into the far face"},
        {{5, 5, -1}, {0, 0, 1}, "axis through voxel lattice points"},
        {{-1, 3, 4.5}, {1, 0, 0}, "in the plateau's face plane y=3"},
        {{-1, 3, 3}, {1, 0, 0}, "along the plateau's edge y=z=3"},
        {{-0.5, -0.5, -0.5}, {1, 1, 1}, "diagonal to the plateau corner (3,3,3)"},
        {{-1, 0.5, 1.5}, {1, 0.9f, 0.6f}, "oblique into a face"},
        {{-1, 7.5, 4.5}, {1, -0.3f, 0}, "oblique from beside the block into its side"},
        {{-1, 8, 4.5}, {1, -1e-3f, 0}, "nearly parallel above the y=7 face"},
        {{5, 12, 4.5}, {0, -1, -0.0f}, "-y axis with -0.0 z"},
    };
    for (float iso : {2.0f, 1.0f, 1.999f, 2.001f, 2.5f, 0.0f})
        for (const R& r : rays) b.ray(vol, iso, world(vol, r.o[0], r.o[1], r.o[2]), r.d, std::string(r.what) + " iso " + num(iso));
    for (float iso : {2.0f, 1.999f})
        for (float angle : {0.0f, 45.0f, 200.0f})
            b.image(vol, iso, CameraParams{angle, 45.0f, 0.0f, 30.0f}, 16, 16, "plateau block iso " + num(iso));
}

// 16-bit data at its limits: uint16 0 / 65535 and int16 -32768 / 32767, with
// isovalues at, next to and between the extremes.
void sixteenBitLimits(CaseBuilder& b) {
    auto inside = [](int x, int y, int z) { return (x - 7) * (x - 7) + (y - 6) * (y - 6) + (z - 5) * (z - 5) < 20; };
    VolumePtr u = b.add(makeVolume<uint16_t>({15, 13, 11}, [&](int x, int y, int z) {
        return inside(x, y, z) ? 65535 : 0;
    }));
    for (float iso : {1.0f, 32767.5f, 65534.0f, 65535.0f, 0.0f})
        b.image(u, iso, CameraParams{20.0f, 45.0f, 0.0f, 15.0f}, 14, 14, "uint16 iso " + num(iso));
    VolumePtr s = b.add(makeVolume<int16_t>({15, 13, 11}, [&](int x, int y, int z) {
        return inside(x, y, z) ? 32767 : -32768;
    }));
    for (float iso : {-32767.0f, -0.5f, 0.0f, 32766.0f, 32767.0f, -32768.0f})
        b.image(s, iso, CameraParams{200.0f, 45.0f, 0.0f, -15.0f}, 14, 14, "int16 iso " + num(iso));
}

// Float data with large values (1e30: the cubic's coefficients stay finite)
// and with denormals (1e-40: the whole field below FLT_MIN).
void floatLargeAndDenormal(CaseBuilder& b) {
    VolumePtr big = b.add(scaledBlob(1e30f, -1e30f));
    for (float iso : {0.0f, 5e29f})
        b.image(big, iso, CameraParams{20.0f, 45.0f, 0.0f, 15.0f}, 14, 14, "1e30 iso " + num(iso));
    VolumePtr tiny = b.add(scaledBlob(1e-40f, 0.0f));
    for (float iso : {5e-41f, 2.5e-41f})
        b.image(tiny, iso, CameraParams{20.0f, 45.0f, 0.0f, 15.0f}, 14, 14, "denormal iso " + num(iso));
}

// Huge float values (+-3e38, near FLT_MAX): corner differences and the
// cubic's coefficients overflow to Inf in float (float rays: the known
// failure); in double they are finite and the double path must be exact.
void floatHuge(CaseBuilder& b) {
    VolumePtr huge = b.add(scaledBlob(3e38f, -3e38f));
    for (float iso : {0.0f, 1e38f})
        b.image(huge, iso, CameraParams{20.0f, 45.0f, 0.0f, 15.0f}, 14, 14, "3e38 iso " + num(iso));
}

// The defined behaviour (core/shading.h, README): cells with a NaN or Inf
// corner are empty, and a gradient that reads such a voxel shades as facing
// the viewer, so every pixel is finite and matches the caster (which skips
// such cells). One bad voxel at (12, 6, 5), a corner of the cells the
// surface crosses (iso 2.5 between the shell value 5 and the outside 0 at
// x = 13), seen from +x.
void nanInfVoxels(CaseBuilder& b) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (float bad : {nan, inf, -inf})
        b.image(b.add(blobWithBadVoxel(bad)), kNanIso, CameraParams{90.0f, 45.0f, 0.0f, 0.0f}, 48, 48,
                std::isnan(bad) ? "NaN" : (bad > 0 ? "+Inf" : "-Inf"));
}

Tolerance floatOnly() {
    Tolerance t;
    t.doubleRays = false;
    return t;
}
Tolerance doubleOnly() {
    Tolerance t;
    t.floatRays = false;
    return t;
}

}  // namespace

void appendVolumeCases(std::vector<Case>& out) {
    const Tolerance def;
    Tolerance far = doubleOnly();
    far.depthDouble = 1e-6, far.probeDouble = 1e-6;  // o + t d ~1e7 cells: 1e-16 relative is ~1e-9 cell
    out.push_back({"near-cameras-wide-and-narrow-fov",
                   "eyes just outside the bounding sphere and inside the volume; 170 and 1e-3 degree fields of view",
                   def, 100, nullptr, nearCamerasWideAndNarrowFov});
    out.push_back({"far-camera-double", "the eye ~1e6 volume widths away (fov 4e-5 degrees), double rays", far, 10,
                   nullptr, farCameraDouble});
    out.push_back({"far-camera-float", "the eye ~1e6 volume widths away, float rays", floatOnly(), 0,
                   "one float ulp of the eye is ~1 cell there: float rays cannot place the hit (use double)",
                   farCameraFloat});
    out.push_back({"slab-volumes", "2x2x2, 2x37x2, 37x2x2 and 2x2x37 volumes from several angles and along the axes",
                   def, 0, nullptr, slabVolumes});
    out.push_back({"prime-dims-and-anisotropic-spacing",
                   "13x17x11 volume; spacing 1:100, 0.01:1 and 1:10 on one axis", def, 120, nullptr,
                   primeDimsAndAnisotropicSpacing});
    out.push_back({"deepest-tree-thin-slab",
                   "a 2048x3x3 slab: tree side 2048, depth 10 (kMaxTreeDepth); rays along, across and oblique", def, 5,
                   nullptr, deepestTreeThinSlab});
    out.push_back({"iso-at-data-min-max-and-voxel-values",
                   "iso at the data minimum (double rays) and maximum and equal to voxel values (plateaus)", def, 60,
                   nullptr, isoAtDataMinMaxAndVoxelValues});
    out.push_back({"iso-at-data-min-float", "iso at the data minimum with float rays: hits at the box entry face",
                   floatOnly(), 0, nullptr, isoAtDataMinFloat});
    out.push_back({"constant-volume", "a constant volume at, just below and just above its value", def, 20, nullptr,
                   constantVolume});
    out.push_back({"label-volumes-and-checkerboards",
                   "integer labels with iso = a label (whole-cell plateaus); checkerboards (saddles, isolated voxels)",
                   def, 100, nullptr, labelVolumesAndCheckerboards});
    out.push_back({"plateau-rays",
                   "rays into, along and at the corner of a label block whose cells are plateaus at iso 2 (hit = "
                   "first point where f - iso is zero or changes sign: the plateau's entry); iso 1, 1.999, 2.001, 0",
                   def, 60, nullptr, plateauRays});
    out.push_back({"sixteen-bit-limits", "uint16 0/65535 and int16 -32768/32767 data, iso at and next to the extremes",
                   def, 100, nullptr, sixteenBitLimits});
    out.push_back({"float-large-and-denormal", "float data of +-1e30 and of denormals (1e-40)", def, 50, nullptr,
                   floatLargeAndDenormal});
    out.push_back({"float-huge-double-rays", "float data of +-3e38 (near FLT_MAX), double rays", doubleOnly(), 20,
                   nullptr, floatHuge});
    out.push_back({"float-huge-float-rays", "float data of +-3e38 (near FLT_MAX), float rays", floatOnly(), 0,
                   "corner differences and the cubic's coefficients overflow to Inf in float", floatHuge});
    out.push_back({"nan-inf-voxels", "one NaN, +Inf or -Inf voxel: its cells are empty, every pixel finite", def, 0,
                   nullptr, nanInfVoxels});
}

}  // namespace detail

TestVolume<float> blobWithBadVoxel(float bad) {
    std::vector<float> v = detail::scaledBlob(10.0f, 0.0f).data();
    v[(std::size_t(5) * 13 + 6) * 15 + 12] = bad;
    return TestVolume<float>(std::move(v), {15, 13, 11}, {1, 1, 1});
}

}  // namespace oct::stability
