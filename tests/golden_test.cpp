// Golden image: `octbench run`'s scene (harness/scenes.h: the 41^3
// Marschner-Lobb volume at iso 0.5, elevation 25 degrees, 3-level macro
// cells) at 128x128, rendered by every renderer and compared per pixel with
// the committed tests/data/golden/marschner-lobb-128.pam (RGBA, 16 bits per
// channel holding value / 2: Blinn-Phong highlights exceed 1; 128 KiB).
// Every other image test is relative (all renderers equal `reference`); this
// one catches a change shared by all six.
//
// Criterion (harness/check/image_diff.h): a pixel differs when hit/miss differs or
// a channel differs by more than 1/255 (the file's quantisation is 1.5e-5); at most 0.1% of the pixels may differ, on hit/miss or colour
// together. Regenerate only on purpose, from a commit whose
// images are known good:
//   OCTBENCH_UPDATE_GOLDEN=1 ./build/tests/golden_test
#include "harness/cpu/cpu_render.h"
#include "harness/data_dir.h"
#include "harness/check/image_diff.h"
#include "harness/scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace oct;

namespace {

constexpr int kSize = 128;
constexpr double kMaxDifferingFraction = 0.001;
constexpr float kScale = 2.0f;  // stored sample = value / kScale * 65535

std::string goldenPath() { return repositoryRoot() + "/tests/data/golden/marschner-lobb-128.pam"; }

// Netpbm PAM, TUPLTYPE RGB_ALPHA, MAXVAL 65535 (big-endian samples), row 0
// at the top (as Frame).
void writePam(const std::string& path, const Frame& f) {
    std::ofstream o(path, std::ios::binary);
    o << "P7\nWIDTH " << f.width << "\nHEIGHT " << f.height << "\nDEPTH 4\nMAXVAL 65535\nTUPLTYPE RGB_ALPHA\nENDHDR\n";
    for (float v : f.rgba) {
        const float c = std::fmin(std::fmax(v / kScale, 0.0f), 1.0f);
        const long q = std::lround(c * 65535.0f);
        o.put(char(q >> 8));
        o.put(char(q & 0xff));
    }
    ASSERT_TRUE(o.good()) << path << ": write failed";
}

bool readPam(const std::string& path, Frame& f) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::string line, key;
    int depth = 0, maxval = 0;
    while (std::getline(in, line) && line != "ENDHDR") {
        std::istringstream l(line);
        l >> key;
        if (key == "WIDTH") l >> f.width;
        if (key == "HEIGHT") l >> f.height;
        if (key == "DEPTH") l >> depth;
        if (key == "MAXVAL") l >> maxval;
    }
    if (depth != 4 || maxval != 65535 || f.width < 1 || f.height < 1) return false;
    std::vector<unsigned char> bytes(std::size_t(f.width) * f.height * 4 * 2);
    in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(bytes.size()));
    if (!in) return false;
    f.rgba.resize(bytes.size() / 2);
    for (std::size_t i = 0; i < f.rgba.size(); ++i)
        f.rgba[i] = float(unsigned(bytes[2 * i]) << 8 | bytes[2 * i + 1]) / 65535.0f * kScale;
    return true;
}

FrameSettings mainJobFrame() {
    FrameSettings s;
    s.width = s.height = kSize;
    s.camera.elevationDeg = kMainJobElevationDeg;
    s.render.iso = kMarschnerLobbIso;
    return s;
}

}  // namespace

TEST(Golden, MainJobMatchesCommittedImage) {
    auto v = std::make_shared<HostVolume>(loadVolumeOrBuiltin(kMainJobVolume));
    auto pv = PreparedVolume::create(v, kDefaultMacroLevels);
    const FrameSettings s = mainJobFrame();
    const Frame ref = pv->renderCpu(kReferenceRenderer, s);
    if (const char* u = std::getenv("OCTBENCH_UPDATE_GOLDEN"); u && std::string(u) == "1") {
        writePam(goldenPath(), ref);
        GTEST_SKIP() << "wrote " << goldenPath();
    }
    Frame golden;
    ASSERT_TRUE(readPam(goldenPath(), golden)) << goldenPath() << ": missing or not an RGBA PAM";
    ASSERT_EQ(golden.width, kSize);
    ASSERT_EQ(golden.height, kSize);
    EXPECT_GT(ref.hitPixels, uint64_t(kSize * kSize / 20)) << "the surface fills part of the frame";
    for (RendererKind k : kAllRenderers) {
        if (!isExact(k)) continue;  // march samples by design; its error is measured by `octbench error`
        const Frame f = k == kReferenceRenderer ? ref : pv->renderCpu(k, s);
        const ImageDiff d = compareImages(f, golden, 1.0f / 255.0f);
        EXPECT_LE(double(d.hitMismatches + d.colourMismatches), kMaxDifferingFraction * double(d.pixels))
            << rendererName(k) << ": " << d.hitMismatches << " hit/miss and " << d.colourMismatches
            << " colour mismatches of " << d.pixels << " pixels (max colour difference " << d.maxColourDiff << ")";
    }
}
