// octbench steps VOLUME --iso X --out FILE: every pixel's sequence of
// traversal steps, traced on the CPU and recorded as they are made, for the
// SIMT warp model of analysis/warp_model.py (issue 9: at 512x512 an octree
// renderer's frame is its slowest warps'; the model says what a warp of 32
// such rays pays under a given loop structure).
//
// A step is one test of a tree node or of a cell's corner range, the
// operations a traversal is made of: m / M a leaf's min/max test that
// excludes / admits the isovalue, n an inner node's test, E / N a cell whose
// corner range excludes / holds the isovalue (N: the exact test runs). The same
// renderer code runs as for `render` (renderPixel over Scene, the generic
// spec), opaque, with flat shading so that no gradient read is recorded.
#include "harness/commands/commands.h"
#include "core/beam.h"
#include "core/octree.h"
#include "core/scene.h"
#include "gpu/launch_config.h"
#include "harness/cpu/cpu_render.h"
#include "harness/options.h"
#include "harness/scenes.h"
#include "variants/variants.h"

#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>

namespace oct {

namespace {

// The steps, recorded as the renderer's own code makes them (the observer
// hooks of core/render.h): every node test, m / M / n, and every cell
// processCell tests, E / N.
struct StepRecordingObserver : NullObserver {
    std::string* steps = nullptr;
    const OctreeLayout* layout = nullptr;
    void nodeTest(int level, bool holdsIso) const {
        steps->push_back(layout->isLeafLevel(level) ? (holdsIso ? 'M' : 'm') : 'n');
    }
    void cell(Int3, bool holdsIso) const { steps->push_back(holdsIso ? 'N' : 'E'); }
    void maskedCell(Int3) const { steps->push_back('e'); }
};

struct StepsOptions {
    std::string volume, out, renderer = "reference", size = "512x512";
    float iso = 0, angle = 0, elevation = 0;
    int macroLevels = 3;
    std::string cellMasks = "off";
    int beam = 0;
};

template <typename V>
void writeSteps(const StepsOptions& o, RendererKind kind, const PreparedVolume& pv, int w, int h, std::ostream& os) {
    const HostVolume& hv = pv.volume();
    VolumeView<V> vol;
    vol.data = reinterpret_cast<const V*>(hv.data.data());
    vol.dims = {int(hv.dims[0]), int(hv.dims[1]), int(hv.dims[2])};
    vol.spacing = {float(hv.spacing[0]), float(hv.spacing[1]), float(hv.spacing[2])};
    OctreeView<V> tree;
    tree.layout = pv.layout();
    tree.nodes = static_cast<const MinMax<V>*>(pv.octreeNodes());
    RenderParams p;
    p.iso = o.iso;
    p.shading.lit = false;  // no gradient reads among the steps
    p.cellMasks = parseCellMasks("--cell-masks", o.cellMasks);
    if (readsCellMasks(kind, p)) p.cellMask = pv.cellMask(o.iso).view;
    CameraParams cam;
    cam.angleDeg = o.angle;
    cam.elevationDeg = o.elevation;
    auto scene = makeScene(vol, tree, cam, w, h, p);
    std::vector<float> starts;  // the beam's (core/beam.h): each ray from its tile's start
    if (o.beam > 0) {
        starts = pv.beamStarts(scene.camera, o.iso, o.beam);
        scene.params.beam = {starts.data(), o.beam, beamTiles(w, o.beam)};
    }
    std::string steps;
    StepRecordingObserver recorder;
    recorder.steps = &steps;
    recorder.layout = &tree.layout;
    withTraversal(kind, [&](auto t) {
        using Traversal = decltype(t);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                steps.clear();
                const PixelResult<float> r = renderPixel<Traversal, float>(scene, x, y, &recorder);
                os << x << ' ' << y << ' ' << (r.hit ? 1 : 0) << ' ' << (steps.empty() ? "-" : steps) << '\n';
            }
    });
}

int steps(const StepsOptions& o) {
    const std::vector<RendererKind> kinds = parseRenderers("--renderer", o.renderer);
    if (kinds.size() != 1) throw CLI::ValidationError("--renderer", "one renderer, not all");
    const RendererKind kind = kinds[0];
    if (needsOracleHints(kind) || samplesField(kind))
        throw CLI::ValidationError("--renderer", std::string(rendererName(kind)) +
                                                     " has no traversal steps to record (" +
                                                     (samplesField(kind) ? "it samples the field, it tests no cells"
                                                                         : "it follows per-pixel hints") + ")");
    int w = 0, h = 0;
    parseSize("--size", o.size, w, h);
    auto v = std::make_shared<HostVolume>(loadVolumeOrBuiltin(o.volume));
    const auto pv = PreparedVolume::create(v, o.macroLevels);
    const std::string tmp = o.out + ".tmp";
    {
        std::ofstream os(tmp);
        if (!os) throw std::runtime_error(o.out + ": cannot write");
        os << "# octbench steps: " << v->source << " iso " << o.iso << " renderer " << rendererName(kind) << " L "
           << o.macroLevels << " size " << w << 'x' << h << " angle " << o.angle << " elevation " << o.elevation
           << " cell_masks " << o.cellMasks << " beam " << o.beam
           << "\n# per pixel: x y hit steps (m/M leaf test empty/non-empty, n inner node test, E/N cell "
              "empty/non-empty, e cell a mask stepped over unread, - none)\n";
        withVoxelType(v->type, [&](auto tag) { writeSteps<decltype(tag)>(o, kind, *pv, w, h, os); });
        if (!os) throw std::runtime_error(o.out + ": write failed");
    }
    if (std::rename(tmp.c_str(), o.out.c_str()) != 0) throw std::runtime_error(o.out + ": cannot rename " + tmp);
    std::printf("wrote %s: %s, %dx%d pixels, renderer %s, L %d\n", o.out.c_str(), v->source.c_str(), w, h,
                rendererName(kind), o.macroLevels);
    return 0;
}

}  // namespace

Command addStepsCommand(CLI::App& app) {
    auto o = std::make_shared<StepsOptions>();
    auto* c = app.add_subcommand(
        "steps", "Write every pixel's sequence of traversal steps (CPU) for the warp model analysis/warp_model.py");
    addSceneOptions(c, o->volume, o->iso);
    c->add_option("--out", o->out, "the steps file to write (text, one line per pixel)")->required();
    c->add_option("--renderer", o->renderer, "renderer name (not oracle or march)")->capture_default_str();
    addViewOptions(c, o->size, o->angle, o->elevation);
    c->add_option("--macro-levels", o->macroLevels, "macro-cell levels L (cells of 2^(L-1))")
        ->check(CLI::Range(kMinMacroLevels, kMaxMacroLevels))
        ->capture_default_str();
    addCellMaskOption(c, o->cellMasks);
    c->add_option("--beam", o->beam, "each ray from its N x N tile's beam start (core/beam.h); 0 = from the eye")
        ->check(CLI::Range(0, kMaxBeamTile))
        ->capture_default_str();
    return {c, [o] { return steps(*o); }};
}

}  // namespace oct
