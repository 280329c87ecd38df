#pragma once
// PNG output (8-bit sRGB, zlib-compressed IDAT), written atomically. Written here rather than
// pulled from an image library: the format is three chunks and zlib does the compression.
#include <filesystem>

#include "core/image/rgba_image.h"

namespace gesturegen::image {

// Writes the image as an 8-bit RGBA PNG (sRGB, straight alpha; an sRGB chunk says so).
void write_png(const std::filesystem::path& path, const RgbaImage& image);

// The PNG file's bytes, for writing elsewhere (tests, other containers).
std::string encode_png(const RgbaImage& image);

}  // namespace gesturegen::image
