// Stability cases about occupancy masks (issue 31, core/cell_mask.h): the
// data where a mask's bit could decide differently from the corners it
// stands for. Check 5 of harness/check/stability.h (the masked outcome equals
// the plain one bit for bit) runs on every case; these put it where a
// comparison could go either way: the isovalue equal to corner values, NaN
// and +-Inf voxels, a crossing that touches only a corner or an edge, -0.0
// against +0.0, and bricks that stick out of the data at every macro size.
#include "harness/check/stability_cases.h"

#include <limits>

namespace oct::stability::detail {

namespace {

// Integer labels 0..4 (uint8), iso equal to each: every cell test compares
// the isovalue with a corner value exactly (iso == lo, iso == hi).
void isoEqualToCornerValues(CaseBuilder& b) {
    std::mt19937 rng(31);
    for (int levels : {2, 3}) {
        VolumePtr vol = b.add(makeVolume<uint8_t>({13, 11, 9}, [&](int, int, int) { return int(rng() % 5); },
                                                  {1, 1, 1}, levels));
        for (float iso : {0.0f, 1.0f, 2.0f, 4.0f})
            b.image(vol, iso, CameraParams{35.0f, 45.0f, 0.0f, 20.0f}, 12, 12,
                    "L" + std::to_string(levels) + " iso " + num(iso));
    }
}

// Scattered NaN, +Inf and -Inf voxels in a float sphere, at every macro
// size: a cell with such a corner is decided by the comparisons of
// cornersHoldIso, in the corners' order, on the mask's side too.
void nanInfScattered(CaseBuilder& b) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (int levels = kMinMacroLevels; levels <= kMaxMacroLevels; ++levels) {
        std::vector<float> v = scaledBlob(10.0f, 0.0f).data();
        int i = 0;
        for (std::size_t at : {std::size_t(5 * 13 * 15 + 6 * 15 + 12), std::size_t(5 * 13 * 15 + 6 * 15 + 2),
                               std::size_t(3 * 13 * 15 + 2 * 15 + 7), std::size_t(8 * 13 * 15 + 10 * 15 + 7),
                               std::size_t(5 * 13 * 15 + 9 * 15 + 9), std::size_t(0)})
            v[at] = (i++ % 3 == 0) ? nan : (i % 3 == 1 ? inf : -inf);
        VolumePtr vol = b.add(TestVolume<float>(std::move(v), {15, 13, 11}, {1, 1, 1}, levels));
        b.image(vol, kNanIso, CameraParams{90.0f, 45.0f, 0.0f, 0.0f}, 24, 24, "L" + std::to_string(levels) + " +x");
        b.image(vol, kNanIso, CameraParams{215.0f, 45.0f, 0.0f, 30.0f}, 24, 24, "L" + std::to_string(levels) + " oblique");
    }
}

// The field is 1 everywhere but at one voxel (a corner) or two adjacent
// voxels (an edge), where it is 0; iso 0 touches the zero set only there, so
// only the cells sharing that corner or edge hold the isovalue. Rays aimed
// at the corner, the edge's midpoint and next to them, and images.
void cornerAndEdgeOnlyCrossings(CaseBuilder& b) {
    auto volumeWith = [&](bool edge) {
        return b.add(makeVolume<float>({9, 8, 10}, [&](int x, int y, int z) {
            const bool zero = (x == 4 && y == 4 && z == 5) || (edge && x == 5 && y == 4 && z == 5);
            return zero ? 0.0f : 1.0f;
        }));
    };
    for (bool edge : {false, true}) {
        VolumePtr vol = volumeWith(edge);
        const std::string what = edge ? "edge" : "corner";
        const double tx = edge ? 4.5 : 4.0;
        for (double dz : {0.0, 1e-3, -1e-3}) {
            const Vec3<float> target = world(vol, tx, 4.0, 5.0 + dz);
            for (Vec3<float> from : {world(vol, tx, 4.0, -3.0), world(vol, -3.0, 4.0, 5.0), world(vol, -2.0, -1.0, -2.5)}) {
                const Vec3<float> d = target - from;
                b.ray(vol, 0.0f, from, d * (1.0f / length(d)), what + " dz " + num(dz));
            }
        }
        for (float iso : {0.0f, 1.0f, 0.5f})
            b.image(vol, iso, CameraParams{30.0f, 45.0f, 0.0f, 15.0f}, 12, 12, what + " iso " + num(iso));
    }
}

// -0.0 and +0.0 voxels with iso -0.0 and +0.0: the masks are kept per
// isovalue by its bits (two builds), and every comparison of the two zeros
// is equality, as in the corners' test.
void signedZeros(CaseBuilder& b) {
    VolumePtr vol = b.add(makeVolume<float>({11, 9, 10}, [&](int x, int y, int z) {
        const int r2 = (x - 5) * (x - 5) + (y - 4) * (y - 4) + (z - 5) * (z - 5);
        return r2 < 6 ? 1.0f : (r2 < 12 ? ((x + y + z) % 2 ? -0.0f : 0.0f) : -1.0f);
    }));
    for (float iso : {0.0f, -0.0f})
        for (float angle : {0.0f, 130.0f})
            b.image(vol, iso, CameraParams{angle, 45.0f, 0.0f, 10.0f}, 12, 12,
                    std::string(std::signbit(iso) ? "iso -0" : "iso +0") + " angle " + num(angle));
}

// Dimensions no brick (4 cells) divides, at every macro size: the bricks at
// the upper faces stick out of the data (their outside bits stay clear), and
// with 4- and 5-level macro cells one leaf spans many bricks.
void bricksAtEveryMacroSize(CaseBuilder& b) {
    for (int levels = kMinMacroLevels; levels <= kMaxMacroLevels; ++levels) {
        std::mt19937 rng(uint32_t(40 + levels));
        VolumePtr vol = b.add(makeVolume<uint8_t>({23, 14, 19}, [&](int x, int y, int z) {
            const double r = std::sqrt(double((x - 11) * (x - 11) + (y - 7) * (y - 7) + (z - 9) * (z - 9)));
            return std::clamp(int(250 - 28 * r) + int(rng() % 30), 0, 255);
        }, {1.0f, 1.2f, 0.8f}, levels));
        for (float angle : {10.0f, 100.0f, 250.0f})
            b.image(vol, 120.0f, CameraParams{angle, 45.0f, 0.0f, 25.0f}, 14, 14,
                    "L" + std::to_string(levels) + " angle " + num(angle));
    }
}

}  // namespace

void appendMaskCases(std::vector<Case>& out) {
    const Tolerance def;
    out.push_back({"mask-iso-equal-to-corner-values",
                   "uint8 labels 0..4, iso equal to each (every cell test compares equal values), L2 and L3", def, 40,
                   nullptr, isoEqualToCornerValues});
    out.push_back({"mask-nan-inf-scattered",
                   "six NaN, +Inf and -Inf voxels in a float sphere, every macro size", def, 50, nullptr,
                   nanInfScattered});
    out.push_back({"mask-corner-and-edge-only-crossings",
                   "iso 0 touching the field only at one voxel (a corner) or two (an edge); rays at and next to "
                   "them",
                   def, 0, nullptr, cornerAndEdgeOnlyCrossings});
    out.push_back({"mask-signed-zeros", "-0.0 and +0.0 voxels, iso -0.0 and +0.0 (masks kept per isovalue's bits)",
                   def, 20, nullptr, signedZeros});
    out.push_back({"mask-bricks-at-every-macro-size",
                   "23x14x19 volume (no brick divides it) at L 2..5: bricks that stick out, leaves over many bricks",
                   def, 60, nullptr, bricksAtEveryMacroSize});
}

}  // namespace oct::stability::detail
