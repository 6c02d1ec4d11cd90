#include "io/image_io.h"

#include "io/volume_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#if OCTBENCH_WITH_OIIO
#include <OpenImageIO/imageio.h>
#endif

namespace oct {
namespace {

// OIIO messages may span lines; ours are one line, like the loaders'.
[[noreturn]] void fail(const std::string& path, std::string why) {
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw std::runtime_error(path + ": " + why);
}

// round(clamp(v, 0, 1) * 255) per channel; NaN becomes 0.
std::vector<uint8_t> quantised(const float* rgba, std::size_t count) {
    std::vector<uint8_t> bytes(count);
    for (std::size_t i = 0; i < count; ++i) {
        float v = rgba[i] > 0.0f ? std::min(rgba[i], 1.0f) : 0.0f;
        bytes[i] = uint8_t(std::lround(v * 255.0f));
    }
    return bytes;
}

}  // namespace

ImageFormat imageFormatFromPath(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".png") return ImageFormat::PNG;
    if (ext == ".exr") return ImageFormat::EXR;
    if (ext == ".pam") return ImageFormat::PAM;
    throw InputError(std::filesystem::path(path).filename().string() +
                     ": unsupported image format (expected .png, .exr or .pam)");
}

bool imageOutputAvailable() {
#if OCTBENCH_WITH_OIIO
    return true;
#else
    return false;
#endif
}

void writeImage(const std::string& path, int width, int height, const float* rgba) {
    const ImageFormat format = imageFormatFromPath(path);
    if (width <= 0 || height <= 0 || !rgba)
        fail(path, "bad image size " + std::to_string(width) + "x" + std::to_string(height) + (rgba ? "" : " or no pixels"));
    const std::size_t count = std::size_t(width) * std::size_t(height) * 4;
    if (format == ImageFormat::PAM) {
        std::vector<uint8_t> bytes = quantised(rgba, count);
        const std::string header = "P7\nWIDTH " + std::to_string(width) + "\nHEIGHT " + std::to_string(height) +
                                   "\nDEPTH 4\nMAXVAL 255\nTUPLTYPE RGB_ALPHA\nENDHDR\n";
        std::ofstream f(path, std::ios::binary);
        f.write(header.data(), std::streamsize(header.size()));
        f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        if (!f.flush()) fail(path, "cannot write");
        return;
    }
#if OCTBENCH_WITH_OIIO
    OIIO::ImageSpec spec(width, height, 4, format == ImageFormat::PNG ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    // Frames are written as rendered; without this OIIO's PNG writer would
    // divide colour by alpha, assuming premultiplied input.
    spec.attribute("oiio:UnassociatedAlpha", 1);
    std::vector<uint8_t> bytes;
    const void* pixels = rgba;
    if (format == ImageFormat::PNG) {
        bytes = quantised(rgba, count);  // here, not by OIIO: exactly round(clamp(v,0,1)*255)
        pixels = bytes.data();
    }
    auto out = OIIO::ImageOutput::create(path);
    if (!out) fail(path, OIIO::geterror());
    if (!out->open(path, spec) || !out->write_image(spec.format, pixels) || !out->close())
        fail(path, out->geterror());
#else
    fail(path, "built without OpenImageIO: PNG and EXR output unavailable (.pam is)");
#endif
}

}  // namespace oct
