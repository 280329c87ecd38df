#pragma once
// A minimal PNG decoder for tests, written from the PNG specification independently of the
// writer: checks the signature and every chunk's CRC, inflates IDAT with zlib and undoes the
// five scanline filters. Handles 8-bit RGBA and RGB, non-interlaced — what the tests need.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <zlib.h>

namespace gesturegen::test {

struct DecodedPng {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> pixels;  // row-major, `channels` bytes per pixel
  std::vector<std::string> chunk_types;
};

inline std::uint32_t read_be32(const std::string& s, std::size_t at) {
  return (std::uint32_t(std::uint8_t(s[at])) << 24) | (std::uint32_t(std::uint8_t(s[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(s[at + 2])) << 8) | std::uint32_t(std::uint8_t(s[at + 3]));
}

inline DecodedPng decode_png(const std::string& file) {
  if (file.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) != 0) throw std::runtime_error("bad signature");
  DecodedPng png;
  std::string idat;
  int bit_depth = 0, color_type = -1, interlace = -1;
  std::size_t at = 8;
  while (at + 12 <= file.size()) {
    const std::uint32_t length = read_be32(file, at);
    const std::string type = file.substr(at + 4, 4);
    const std::string data = file.substr(at + 8, length);
    const std::uint32_t crc = read_be32(file, at + 8 + length);
    const std::string typed = type + data;
    if (crc32(0, reinterpret_cast<const Bytef*>(typed.data()), static_cast<uInt>(typed.size())) != crc)
      throw std::runtime_error("bad CRC in " + type);
    png.chunk_types.push_back(type);
    if (type == "IHDR") {
      png.width = static_cast<int>(read_be32(data, 0));
      png.height = static_cast<int>(read_be32(data, 4));
      bit_depth = std::uint8_t(data[8]);
      color_type = std::uint8_t(data[9]);
      interlace = std::uint8_t(data[12]);
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      break;
    }
    at += 12 + length;
  }
  if (bit_depth != 8 || interlace != 0 || (color_type != 6 && color_type != 2))
    throw std::runtime_error("unsupported PNG kind");
  png.channels = color_type == 6 ? 4 : 3;
  const std::size_t stride = static_cast<std::size_t>(png.width) * png.channels;
  std::vector<std::uint8_t> raw((stride + 1) * png.height);
  uLongf raw_size = static_cast<uLongf>(raw.size());
  if (uncompress(raw.data(), &raw_size, reinterpret_cast<const Bytef*>(idat.data()),
                 static_cast<uLong>(idat.size())) != Z_OK || raw_size != raw.size())
    throw std::runtime_error("IDAT does not inflate to the image size");
  png.pixels.assign(stride * png.height, 0);
  const int bpp = png.channels;
  for (int y = 0; y < png.height; ++y) {
    const std::uint8_t filter = raw[y * (stride + 1)];
    const std::uint8_t* in = raw.data() + y * (stride + 1) + 1;
    std::uint8_t* out = png.pixels.data() + y * stride;
    const std::uint8_t* up = y > 0 ? out - stride : nullptr;
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= std::size_t(bpp) ? out[i - bpp] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= std::size_t(bpp)) ? up[i - bpp] : 0;
      int predictor = 0;
      switch (filter) {
        case 0: predictor = 0; break;
        case 1: predictor = a; break;
        case 2: predictor = b; break;
        case 3: predictor = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          predictor = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default: throw std::runtime_error("bad filter type");
      }
      out[i] = static_cast<std::uint8_t>(in[i] + predictor);
    }
  }
  return png;
}

}  // namespace gesturegen::test
