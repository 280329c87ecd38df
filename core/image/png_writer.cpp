#include "core/image/png_writer.h"

#include <cstdint>
#include <stdexcept>
#include <string>

#include <zlib.h>

#include "core/common/atomic_file.h"

namespace gesturegen::image {

namespace {

void append_u32(std::string& out, std::uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((value >> shift) & 0xFF));
}

// A chunk is length, type, data, CRC-32 of type + data (PNG spec §5.3).
void append_chunk(std::string& out, const char type[4], const std::string& data) {
  append_u32(out, static_cast<std::uint32_t>(data.size()));
  const std::string typed = std::string(type, 4) + data;
  out += typed;
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(typed.data()),
                          static_cast<uInt>(typed.size()));
  append_u32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

std::string encode_png(const RgbaImage& image) {
  if (image.width <= 0 || image.height <= 0) throw std::invalid_argument("encode_png: empty image");
  const std::vector<std::uint8_t> rgba = to_srgb8_rgba(image);
  // Each scanline starts with its filter type; 1 (Sub: difference to the pixel on the left)
  // compresses flat backgrounds and anti-aliased edges well and is trivial to apply.
  const std::size_t stride = static_cast<std::size_t>(image.width) * 4;
  std::string raw;
  raw.reserve((stride + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    raw.push_back(1);
    const std::uint8_t* row = rgba.data() + y * stride;
    for (std::size_t i = 0; i < stride; ++i)
      raw.push_back(static_cast<char>(row[i] - (i >= 4 ? row[i - 4] : 0)));
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(compressed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(compressed.data()), &compressed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()), 9) != Z_OK)
    throw std::runtime_error("encode_png: zlib compression failed");
  compressed.resize(compressed_size);

  std::string png = "\x89PNG\r\n\x1a\n";
  std::string header;
  append_u32(header, static_cast<std::uint32_t>(image.width));
  append_u32(header, static_cast<std::uint32_t>(image.height));
  header += std::string("\x08\x06\x00\x00\x00", 5);  // 8 bits, RGBA, deflate, adaptive filters, no interlace
  append_chunk(png, "IHDR", header);
  append_chunk(png, "sRGB", std::string("\x00", 1));  // perceptual rendering intent
  append_chunk(png, "IDAT", compressed);
  append_chunk(png, "IEND", "");
  return png;
}

void write_png(const std::filesystem::path& path, const RgbaImage& image) {
  write_text_atomically(path, encode_png(image));
}

}  // namespace gesturegen::image
