// The stability suite of issue #12 ("Stiff and extreme cases"): a registry of
// named cases, each a set of rays (1x1 ray cameras) and images (orbit
// cameras) over its own small volumes, with what it checks and its
// tolerance. Run by tests/stability_test.cpp (every case, on the CPU) and by
// `octbench stability` (harness/commands/stability.cpp: on the CPU, or
// through the GPU kernels).
//
// Every ray of every case, for every exact renderer (variants/variants.h:
// isExact, not needsOracleHints), in float and in double on the CPU:
//   1. it terminates: counters.capHits == 0 (the iteration caps only detect bugs);
//   2. no NaN or Inf reaches the colour;
//   3. the renderers agree bit for bit (hit, colour, shaded point), per precision;
//   4. it matches the brute-force caster (truth/ground_truth.h) on the very
//      ray the renderer casts: hit/miss equal and the first crossing within
//      the case's depth tolerance (default 2e-3 cell for float rays, 1e-9 cell
//      for double; tests/ground_truth_test.cpp says where those come from).
//      A disagreement is excused only where the true answer is
//      ill-conditioned: moving the ray origin by +-probe cells (1e-4 float,
//      1e-9 double) along any axis flips the caster's hit/miss or moves its
//      hit by more than the tolerance;
//   5. with occupancy masks (core/cell_mask.h; every renderer that reads
//      them) it gives the outcome without them, bit for bit.
// Through the GPU kernels (float rays, colour only: the kernels do not
// report the hit point): 1, 2, and 4's hit/miss rule per renderer, with and
// without masks, and each image's hit/miss and colour against its CPU twin
// (reported per case).
#pragma once

#include "harness/check/truth_scene.h"
#include "harness/cpu/cpu_render.h"
#include "io/volume_io.h"

#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace oct::stability {

using truth::TestVolume;

struct Tolerance {
    double depthFloat = 2e-3, depthDouble = 1e-9;  // cells: renderer's first shaded point to the truth's
    double probeFloat = 1e-4, probeDouble = 1e-9;  // cells: the ill-conditioning probe
    bool truth = true;                             // compare with the caster (off: only 1-3)
    bool floatRays = true, doubleRays = true;
    bool finite = true;  // check 2
    // core/grid.h's half-open cells put a ray lying in the data box's upper
    // face plane outside; the caster's closed box sees the face. With this
    // set the renderers must miss and the caster must hit (the difference is
    // pinned down, not excused).
    bool upperFaceConvention = false;
};
// "depth <= 2e-3 cell float, 1e-9 double; ..." for the case lines.
std::string describe(const Tolerance& t);

using AnyVolume = std::variant<TestVolume<uint8_t>, TestVolume<int16_t>, TestVolume<uint16_t>, TestVolume<float>>;
// A case volume as the GPU backend takes it (PreparedVolume::create at
// macroLevels(v): the same octree, built by the same code).
std::shared_ptr<const HostVolume> hostVolume(const AnyVolume& v);
int macroLevels(const AnyVolume& v);

// One image to check: a 1x1 ray camera, or an orbit camera (kept as its
// CameraParams so the GPU frames it by its own recipe, core/scene.h).
struct Job {
    std::shared_ptr<const AnyVolume> volume;
    float iso = 0;
    Camera camera{};
    bool orbit = false;
    CameraParams orbitParams;
    std::string label;
    Tolerance tol;
    int pixels() const { return camera.width * camera.height; }
};

// What a case's function yields its volumes and rays into.
class CaseBuilder {
public:
    explicit CaseBuilder(const Tolerance& base) : tol(base) {}
    Tolerance tol;  // the case's tolerance; a job may pass a variant of it

    template <typename V>
    std::shared_ptr<const AnyVolume> add(TestVolume<V> v) {
        return std::make_shared<const AnyVolume>(std::move(v));
    }
    // One ray from world point o along d.
    void ray(const std::shared_ptr<const AnyVolume>& v, float iso, Vec3<float> o, Vec3<float> d, std::string label);
    void ray(const std::shared_ptr<const AnyVolume>& v, float iso, Vec3<float> o, Vec3<float> d, std::string label,
             const Tolerance& t);
    // Every pixel of a w x h image through the orbit camera cp.
    void image(const std::shared_ptr<const AnyVolume>& v, float iso, const CameraParams& cp, int w, int h,
               std::string label);
    void image(const std::shared_ptr<const AnyVolume>& v, float iso, const CameraParams& cp, int w, int h,
               std::string label, const Tolerance& t);
    // A precondition of the case (e.g. the tree depth it is about); false
    // fails the case with `what`.
    void require(bool ok, std::string what);

    std::vector<Job> jobs;
    std::vector<std::string> broken;  // failed preconditions
};

struct Case {
    const char* name;
    const char* checks;       // one line: what it checks
    Tolerance tol;            // its jobs' tolerance unless a job says otherwise
    int minTruthHits;         // truth hits (double rays) it must exceed with both precisions run (not vacuous)
    const char* knownFailure;  // null, or why it fails today (not counted; --include-known)
    void (*build)(CaseBuilder&);
};
// The registry, in a fixed order (harness/stability_cases*.cpp).
const std::vector<Case>& cases();
const Case* findCase(const std::string& name);

// Where a renderer's GPU image comes from (harness/check/stability_session.h
// implements it over Session). Images are float RGBA, row 0 at the top.
struct DeviceImage {
    std::vector<float> rgba;
    uint64_t capHits = 0;
    std::string error;  // non-empty: no image (the device could not run this job)
};
class DeviceRenderer {
public:
    virtual ~DeviceRenderer() = default;
    virtual std::string label() const = 0;
    // masks: with occupancy masks (RenderParams::cellMasks).
    virtual DeviceImage render(RendererKind kind, const Job& job, bool masks) = 0;
};

struct RunOptions {
    bool floatRays = true, doubleRays = true;
    DeviceRenderer* device = nullptr;  // null: the CPU only
};

struct CaseResult {
    std::string name;
    int rays = 0;       // pixels and rays checked
    int truthHits = 0;  // of the caster, double rays (float ones where double is off)
    int excused = 0;    // truth disagreements on ill-conditioned rays
    double worstFloat = 0, worstDouble = 0;  // largest depth error within the checks, cells
    double tolFloat = 0, tolDouble = 0;      // the tolerance it met (largest over the case's jobs)
    uint64_t failureCount = 0;
    std::vector<std::string> failures;  // the first few, one line each
    // Through the device (when RunOptions::device): ray x renderer pairs.
    bool device = false;
    uint64_t deviceChecks = 0, deviceFailures = 0;
    uint64_t hitMissVsCpu = 0;          // GPU hit/miss != the same renderer's CPU float hit/miss
    uint64_t hitMissVsCpuIllCond = 0;   // of those, on ill-conditioned rays
    uint64_t colourVsCpu = 0;           // colour differs from the CPU's by more than 1/255
    double maxColourDiff = 0;
    bool pass() const { return failureCount == 0; }
    void fail(const std::string& s);
};

CaseResult runCase(const Case& c, const RunOptions& o);

// The NaN/Inf voxel cases' volumes: a float blob with one voxel (a corner of
// cells the surface crosses) set to `bad`; iso kNanIso.
constexpr float kNanIso = 2.5f;
TestVolume<float> blobWithBadVoxel(float bad);

}  // namespace oct::stability
