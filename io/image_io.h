// Image writers for rendered frames: PNG (8-bit RGBA) and EXR (float RGBA),
// through OpenImageIO when built with it (OCTBENCH_WITH_OIIO), and PAM
// (Netpbm's 8-bit RGB_ALPHA) always.
#pragma once

#include <string>

namespace oct {

enum class ImageFormat { PNG, EXR, PAM };

// By extension, case-insensitive: .png, .exr or .pam; InputError otherwise.
ImageFormat imageFormatFromPath(const std::string& path);
// False when built without OpenImageIO: writeImage then throws for PNG and EXR.
bool imageOutputAvailable();
// rgba holds width*height*4 floats, row 0 at the top. PNG and PAM store
// round(clamp(v, 0, 1) * 255) per channel as given (no alpha un-premultiply);
// EXR stores full 32-bit floats. Throws std::runtime_error naming the path.
void writeImage(const std::string& path, int width, int height, const float* rgba);

}  // namespace oct
