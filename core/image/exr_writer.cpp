#include "core/image/exr_writer.h"

#include <vector>

#include <ImfRgbaFile.h>

#include "core/common/atomic_file.h"

namespace gesturegen::image {

void write_exr(const std::filesystem::path& path, const RgbaImage& image) {
  std::vector<Imf::Rgba> pixels(static_cast<std::size_t>(image.width) * image.height);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const float* p = image.pixels.data() + 4 * i;
    pixels[i] = Imf::Rgba(p[0], p[1], p[2], p[3]);
  }
  write_file_atomically(path, [&](const std::filesystem::path& temp_path) {
    Imf::RgbaOutputFile file(temp_path.c_str(), image.width, image.height, Imf::WRITE_RGBA);
    file.setFrameBuffer(pixels.data(), 1, static_cast<std::size_t>(image.width));
    file.writePixels(image.height);
  });
}

}  // namespace gesturegen::image
