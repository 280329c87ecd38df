#pragma once
// PNG decoding for tests through Debian's libpng (its simplified API), independent of gesturegen's
// own writer: libpng checks the signature, the chunk order and every chunk's CRC, inflates and
// unfilters, and fails on anything malformed. The pixels come back as 8-bit RGBA or RGB
// (whichever the file holds), row-major, exactly as stored (no colour conversion).
#include <png.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace gesturegen::test {

struct DecodedPng {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;  // row-major, `channels` bytes per pixel
};

inline DecodedPng decode_png(const std::string& file) {
  png_image image;
  std::memset(&image, 0, sizeof image);
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, file.data(), file.size()))
    throw std::runtime_error(std::string("libpng: ") + image.message);
  if ((image.format & PNG_FORMAT_FLAG_COLOR) == 0 || (image.format & PNG_FORMAT_FLAG_COLORMAP) != 0 ||
      (image.format & PNG_FORMAT_FLAG_LINEAR) != 0) {
    png_image_free(&image);
    throw std::runtime_error("not an 8-bit truecolour PNG");
  }
  DecodedPng png;
  const bool alpha = (image.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  image.format = alpha ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;  // as stored: no conversion happens
  png.width = static_cast<int>(image.width);
  png.height = static_cast<int>(image.height);
  png.channels = alpha ? 4 : 3;
  png.pixels.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, png.pixels.data(), 0, nullptr))
    throw std::runtime_error(std::string("libpng: ") + image.message);
  return png;
}

}  // namespace gesturegen::test
