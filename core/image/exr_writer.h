#pragma once
// OpenEXR output of an RgbaImage: linear light, premultiplied alpha (the EXR convention), half
// floats, for compositing. Written atomically.
#include <filesystem>

#include "core/image/rgba_image.h"

namespace gesturegen::image {

void write_exr(const std::filesystem::path& path, const RgbaImage& image);

}  // namespace gesturegen::image
