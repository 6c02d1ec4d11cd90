// Stability cases made of lone rays (issue #12, "Stiff and extreme cases"):
// signed-zero and nearly parallel directions, rays through lattice points,
// grazing the box, origins inside and on it, tangents and a vanishing cubic
// coefficient. Each ray is a 1x1 image through truth::rayCamera.
#include "harness/check/stability_cases.h"

namespace oct::stability::detail {

namespace {

// Direction components exactly 0.0 and -0.0 (every sign combination) along
// each axis both ways, from outside the box, on cell centres, cell planes,
// node planes (multiples of 4, 8, 16 cells) and the lower box face planes
// (the ray lies in the plane: it belongs to the cell above, core/grid.h).
void axisParallelSignedZeros(CaseBuilder& b) {
    VolumePtr vol = b.add(blob());
    const Int3 n{21, 19, 17};
    const double offsets[] = {0.0, 0.5, 3.0, 4.0, 7.5, 8.0, 9.25, 12.0, 16.0};
    for (int a = 0; a < 3; ++a)
        for (float sign : {1.0f, -1.0f})
            for (float z1 : {0.0f, -0.0f})
                for (float z2 : {0.0f, -0.0f})
                    for (double u : offsets)
                        for (double w : offsets) {
                            int bb = (a + 1) % 3, c = (a + 2) % 3;
                            if (u > n[bb] - 1 || w > n[c] - 1) continue;
                            double cp[3];
                            cp[a] = sign > 0 ? -5.0 : n[a] + 4.0;
                            cp[bb] = u, cp[c] = w;
                            b.ray(vol, kBlobIso, world(vol, cp[0], cp[1], cp[2]), axisDir(a, sign, z1, z2),
                                  "axis " + std::to_string(a) + (sign > 0 ? "+" : "-") + " at " + num(u) + "," +
                                      num(w) + (std::signbit(z1) ? " -0" : " +0") + (std::signbit(z2) ? "-0" : "+0"));
                        }
}

// Nearly parallel to cell faces and node mid-planes: an axis direction tilted
// by 1e-9 ... 1e-3 in each other axis (both signs), from points on those
// planes: the walk must see the one plane crossing, or none, exactly.
void nearlyParallelToPlanes(CaseBuilder& b) {
    VolumePtr vol = b.add(blob());
    const Int3 n{21, 19, 17};
    for (int a = 0; a < 3; ++a)
        for (float tilt : {1e-9f, 1e-7f, 1e-5f, 1e-3f})
            for (float s1 : {1.0f, -1.0f})
                for (float s2 : {0.0f, 1.0f, -1.0f})
                    for (double u : {3.0, 4.0, 8.0, 16.0, 5.5})
                        for (double w : {4.0, 8.0, 7.25}) {
                            int bb = (a + 1) % 3, c = (a + 2) % 3;
                            if (u > n[bb] - 1 || w > n[c] - 1) continue;
                            double cp[3];
                            cp[a] = -3.0, cp[bb] = u, cp[c] = w;
                            b.ray(vol, kBlobIso, world(vol, cp[0], cp[1], cp[2]), axisDir(a, 1.0f, s1 * tilt, s2 * tilt),
                                  "axis " + std::to_string(a) + " tilt " + num(tilt) + " at " + num(u) + "," + num(w));
                        }
}

// Rays through node corners (multiples of 4 and 8 cells), cell edges and
// cell centres along lattice diagonals, where two or three axes' plane
// events fall on the same t.
void throughCornersEdgesCentres(CaseBuilder& b) {
    VolumePtr vol = b.add(blob());
    const Vec3<float> dirs[] = {{1, 1, 1}, {1, -1, 1}, {-1, -1, 1}, {1, 1, 0}, {1, 0, -1}, {0, -1, 1}, {2, 1, 1}};
    const double pts[][3] = {{8, 8, 8}, {4, 4, 4}, {8, 4, 12}, {16, 8, 8}, {8, 8, 5.5}, {7.5, 8, 8},
                             {10.5, 9.5, 8.5}, {6.5, 6.5, 6.5}, {12, 12, 4}};
    for (const auto& q : pts)
        for (Vec3<float> d : dirs)
            for (float sgn : {1.0f, -1.0f}) {
                // Back off 30 units along -d from the point, in exact steps.
                Vec3<float> dd = d * sgn;
                Vec3<float> o = world(vol, q[0], q[1], q[2]) - dd * 30.0f;
                b.ray(vol, kBlobIso, o, dd, "through (" + num(q[0]) + "," + num(q[1]) + "," + num(q[2]) + ")");
            }
}

// Grazing the data box: rays in the lower face planes, along box edges,
// touching only a box edge or corner, and entering exactly through a corner.
VolumePtr diagonalRamp(CaseBuilder& b) {
    // A field that is on the surface at the box's lower faces too: iso hits there.
    return b.add(makeVolume<float>({13, 11, 9}, [](int x, int y, int z) { return double(x + y + z); }));
}
void grazingTheBox(CaseBuilder& b) {
    VolumePtr vol = diagonalRamp(b);
    for (float iso : {0.0f, 0.5f, 3.5f, 10.0f}) {
        const std::string at = " iso " + num(iso);
        b.ray(vol, iso, world(vol, -2, 3, 0), {1, 0, 0}, "in face z=0 along x" + at);
        b.ray(vol, iso, world(vol, -2, -2, 0), {1, 1, 0}, "in face z=0 diagonal" + at);
        b.ray(vol, iso, world(vol, -2, 0, 0), {1, 0, 0}, "along edge y=z=0" + at);
        b.ray(vol, iso, world(vol, -1, 1, 4), {1, -1, 0}, "touching edge x=y=0" + at);
        b.ray(vol, iso, world(vol, -2, -2, -2), {1, 1, 1}, "entering at corner 000" + at);
        b.ray(vol, iso, world(vol, -1, -1, 1), {1, 1, -1}, "touching corner 000" + at);
        // Just outside a face (1e-4 cell), parallel: a miss; just inside it.
        b.ray(vol, iso, world(vol, -2, 3, -1e-4), {1, 0, 0}, "1e-4 below face z=0" + at);
        b.ray(vol, iso, world(vol, -2, 3, 1e-4), {1, 0, 0.0f}, "1e-4 inside face z=0" + at);
    }
}

// A documented convention difference, not a failure: a ray lying in the data
// box's upper face plane (z = dims.z - 1) is outside for core/grid.h (cells
// are half-open, [k, k+1)), while the caster's box is closed and sees the
// surface on that face. Checked: the renderers miss, terminate and agree and
// the caster hits (so the difference is real and pinned down); a ray in the
// lower face plane z = 0 hits in both.
void upperFacePlaneConvention(CaseBuilder& b) {
    VolumePtr vol = diagonalRamp(b);
    const float iso = 14.5f;  // x + y + z = 14.5 crosses both faces' planes
    Tolerance upper = b.tol;
    upper.upperFaceConvention = true;
    b.ray(vol, iso, world(vol, -2, 3, 8), {1, 0, 0}, "in the upper face z=8", upper);
    b.ray(vol, iso, world(vol, -2, 3, 0), {1, 0, 0}, "in the lower face z=0");
}

// Origins inside the volume (inside and outside the surface), on a face and on
// a box corner, with seeded random directions: the ray starts at t = 0 there.
void originsInsideOnFaceOnCorner(CaseBuilder& b) {
    VolumePtr vol = b.add(blob());
    std::mt19937 rng(3);
    std::normal_distribution<float> g;
    const double origins[][3] = {{10, 9, 8}, {10.5, 9.5, 8.5}, {4, 4, 4},   {2.2, 15.1, 3.3}, {0, 9, 8},
                                 {20, 9, 8}, {10, 0, 8},       {10, 9, 16}, {0, 0, 0},       {20, 18, 16},
                                 {0, 18, 0}, {8, 8, 8}};
    for (const auto& c : origins)
        for (int i = 0; i < 24; ++i) {
            Vec3<float> d{g(rng), g(rng), g(rng)};
            b.ray(vol, kBlobIso, world(vol, c[0], c[1], c[2]), d,
                  "origin (" + num(c[0]) + "," + num(c[1]) + "," + num(c[2]) + ") #" + std::to_string(i));
        }
}

// Tangent rays (double roots): f = x y is reproduced exactly by trilinear
// interpolation, and the ray (a - s, a + s) touches f = a^2 at (a, a) only.
// At the tangent either answer is within rounding of the truth (ill-
// conditioned: excused); just below it the two crossings 2 sqrt(delta) apart
// must be found, the first one; just above it, none.
void tangentRays(CaseBuilder& b) {
    VolumePtr vol = b.add(makeVolume<float>({12, 12, 5}, [](int x, int y, int) { return double(x) * y; }));
    const double a = 4.25;  // a^2 = 18.0625, exact in float
    for (double z : {1.5, 2.0, 2.7})
        for (float delta : {0.0f, 1e-2f, 1e-4f, -1e-2f, -1e-4f}) {
            float iso = float(a * a) - delta;
            std::string at = " z=" + num(z) + " iso a^2-" + num(delta);
            b.ray(vol, iso, world(vol, a - 4, a + 4, z), {1, -1, 0}, "tangent" + at);
            b.ray(vol, iso, world(vol, a + 4, a - 4, z), {-1, 1, 0.0f}, "tangent reversed" + at);
        }
}

// A cubic whose leading coefficient is near zero: f = x + 2y + 3z + eps x y z
// (reproduced exactly by trilinear interpolation) with eps from 1e-3 to 0, on
// oblique rays, so d3 = eps-sized against d1 ~ 1: the quadratic/linear
// fall-backs and the cancellation-free extrema must hold.
void nearZeroLeadingCoefficient(CaseBuilder& b) {
    std::mt19937 rng(8);
    std::normal_distribution<float> g;
    for (double eps : {1e-3, 1e-6, 1e-9, 0.0}) {
        VolumePtr vol = b.add(makeVolume<float>({11, 10, 9}, [&](int x, int y, int z) {
            return double(x) + 2.0 * y + 3.0 * z + eps * x * y * z;
        }));
        for (int i = 0; i < 40; ++i) {
            Vec3<float> o = world(vol, -4 + 2 * g(rng), 4 + 3 * g(rng), -5);
            Vec3<float> d{0.3f + 0.2f * g(rng), 0.1f * g(rng), 1.0f};
            b.ray(vol, 20.0f + 0.37f * float(i), o, d, "eps " + num(eps) + " #" + std::to_string(i));
        }
    }
}

}  // namespace

void appendRayCases(std::vector<Case>& out) {
    const Tolerance def;
    out.push_back({"axis-parallel-signed-zeros",
                   "directions with 0.0/-0.0 components along each axis both ways, on cell, node and face planes",
                   def, 100, nullptr, axisParallelSignedZeros});
    out.push_back({"nearly-parallel-to-planes",
                   "axis directions tilted by 1e-9..1e-3 from points on cell faces and node mid-planes", def, 100,
                   nullptr, nearlyParallelToPlanes});
    out.push_back({"through-corners-edges-centres",
                   "lattice diagonals through node corners, cell edges and centres (coincident plane events)", def,
                   50, nullptr, throughCornersEdgesCentres});
    out.push_back({"grazing-the-box",
                   "rays in the lower face planes, along and touching box edges and corners, 1e-4 off a face", def, 0,
                   nullptr, grazingTheBox});
    out.push_back({"upper-face-plane-convention",
                   "a ray in the upper face plane misses (half-open cells) where the closed-box caster hits", def, 0,
                   nullptr, upperFacePlaneConvention});
    out.push_back({"origins-inside-on-face-on-corner",
                   "ray origins inside the volume and the surface, on a face, on a box corner (random directions)",
                   def, 60, nullptr, originsInsideOnFaceOnCorner});
    out.push_back({"tangent-rays", "double roots: rays tangent to f = xy = iso, and iso 1e-4..1e-2 above and below",
                   def, 10, nullptr, tangentRays});
    out.push_back({"near-zero-leading-coefficient",
                   "cubics with leading coefficient 1e-3..0 against a linear term ~1 (f = x+2y+3z+eps xyz)", def, 30,
                   nullptr, nearZeroLeadingCoefficient});
}

}  // namespace oct::stability::detail
