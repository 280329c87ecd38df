#include "retarget/gltf_document.h"

#include <algorithm>
#include <cstring>
#include <fstream>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/input_limits.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"

namespace gesturegen {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;
constexpr uint32_t kChunkBin = 0x004E4942;

uint32_t read_u32(const std::string& bytes, size_t at) {
  uint32_t value;
  std::memcpy(&value, bytes.data() + at, 4);
  return value;  // GLB is little-endian, as is every machine we build for
}

void put_u32(std::string& out, uint32_t value) {
  char bytes[4];
  std::memcpy(bytes, &value, 4);
  out.append(bytes, 4);
}

bool is_data_uri(const std::string& uri) { return uri.rfind("data:", 0) == 0; }

std::string percent_decode(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

std::string percent_encode_path(const std::string& path) {
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || std::strchr("/-_.~!$&'()*+,;=:@", c)) out.push_back(static_cast<char>(c));
    else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      out += hex;
    }
  }
  return out;
}

std::vector<uint8_t> decode_data_uri(const std::string& uri, const std::string& source,
                                     const std::string& field) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos || uri.substr(0, comma).find(";base64") == std::string::npos)
    throw InputError(source, field, "is a data: URI that is not base64");
  return base64_decode(uri.substr(comma + 1), source, field);
}

// Every buffer view inside its buffer and every image URI a string, so that whatever reads or
// rewrites them later (accessors, the GLB writer) can trust their types and ranges.
void check_views_and_images(const GltfDocument& document) {
  const JsonFields root(document.json, document.source, "");
  const json& views = root.array("bufferViews");
  for (size_t v = 0; v < views.size(); ++v) {
    const JsonFields view(views[v], document.source, "bufferViews[" + std::to_string(v) + "]");
    const int64_t buffer = view.required_integer("buffer", 0, INT32_MAX);
    if (size_t(buffer) >= document.buffers.size()) throw InputError(document.source, view.field("buffer"), "does not exist");
    const uint64_t size = document.buffers[size_t(buffer)].size();
    const auto offset = uint64_t(view.integer("byteOffset", 0, 0, INT64_MAX));
    const auto length = uint64_t(view.required_integer("byteLength", 0, INT64_MAX));
    if (offset > size || length > size - offset)
      throw InputError(document.source, view.field("byteLength"), "runs past the end of buffer " + std::to_string(buffer));
  }
  const json& images = root.array("images");
  for (size_t i = 0; i < images.size(); ++i)
    JsonFields(images[i], document.source, "images[" + std::to_string(i) + "]").text("uri", "");
}

// The first `length` bytes of the file a buffer's relative URI names. An asset refers to its
// files relative to itself: an absolute path or another scheme (file://, http://) is refused,
// and so is anything but a regular file (a device would never end).
std::vector<uint8_t> read_external_buffer(const fs::path& base_dir, const std::string& uri, uint64_t length,
                                          const std::string& source, const std::string& field) {
  const std::string decoded = percent_decode(uri);
  if (decoded.empty() || decoded.front() == '/' || uri.find(':') != std::string::npos)
    throw InputError(source, field, "'" + uri + "' is not a relative path; a glTF asset refers to its files relative to itself");
  const fs::path path = base_dir / decoded;
  std::error_code error;
  if (!fs::is_regular_file(path, error))
    throw InputError(source, field, "'" + uri + "' is not a file beside the asset (" + path.string() + ")");
  // byteLength may be less than the file (the rest is unused): only that much is read.
  const uint64_t wanted = std::min<uint64_t>(length, fs::file_size(path, error));
  if (wanted > limits::kMaxFileBytes)
    throw InputError(source, field, "'" + uri + "' is larger than the " + std::to_string(limits::kMaxFileBytes >> 20) +
                                        " MiB a buffer may hold");
  std::vector<uint8_t> data(static_cast<size_t>(wanted));
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size())))
    throw InputError(source, field, "'" + uri + "' cannot be read");
  return data;
}

// An external URI as a path relative to `to_dir`, for a file that lives at base/uri.
std::string rebase_uri(const std::string& uri, const fs::path& base, const fs::path& to_dir) {
  if (uri.empty() || is_data_uri(uri) || uri.find("://") != std::string::npos) return uri;
  const fs::path target = fs::weakly_canonical(fs::absolute(base / percent_decode(uri)));
  const fs::path relative = target.lexically_relative(fs::weakly_canonical(fs::absolute(to_dir)));
  return percent_encode_path((relative.empty() ? target : relative).generic_string());
}

}  // namespace

std::string base64_encode(const std::vector<uint8_t>& bytes) {
  static const char* alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = static_cast<uint32_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) n |= static_cast<uint32_t>(bytes[i + 1]) << 8;
    if (i + 2 < bytes.size()) n |= bytes[i + 2];
    out.push_back(alphabet[(n >> 18) & 63]);
    out.push_back(alphabet[(n >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? alphabet[(n >> 6) & 63] : '=');
    out.push_back(i + 2 < bytes.size() ? alphabet[n & 63] : '=');
  }
  return out;
}

std::vector<uint8_t> base64_decode(const std::string& text, const std::string& source,
                                   const std::string& field) {
  std::vector<uint8_t> out;
  uint32_t accumulator = 0;
  int bits = 0;
  for (char c : text) {
    int value;
    if (c >= 'A' && c <= 'Z') value = c - 'A';
    else if (c >= 'a' && c <= 'z') value = c - 'a' + 26;
    else if (c >= '0' && c <= '9') value = c - '0' + 52;
    else if (c == '+' || c == '-') value = 62;
    else if (c == '/' || c == '_') value = 63;
    else if (c == '=' || c == '\n' || c == '\r') continue;
    else throw InputError(source, field, "has a character that is not base64");
    accumulator = (accumulator << 6) | static_cast<uint32_t>(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((accumulator >> bits) & 0xFF));
    }
  }
  return out;
}

int GltfDocument::append_buffer_view(const std::vector<uint8_t>& bytes) {
  if (!json.contains("buffers") || json["buffers"].empty()) {
    json["buffers"] = nlohmann::json::array({nlohmann::json{{"byteLength", 0}}});
    buffers.assign(1, {});
  }
  auto& data = buffers[0];
  while (data.size() % 4) data.push_back(0);
  const size_t offset = data.size();
  data.insert(data.end(), bytes.begin(), bytes.end());
  json["buffers"][0]["byteLength"] = data.size();
  buffer0_changed = true;
  if (!json.contains("bufferViews")) json["bufferViews"] = nlohmann::json::array();
  json["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes.size()}});
  return static_cast<int>(json["bufferViews"].size()) - 1;
}

GltfDocument read_gltf_document(const fs::path& path) {
  GltfDocument document;
  document.source = path.string();
  document.base_dir = path.parent_path();
  const std::string bytes = read_whole_file(path);
  const std::string& source = document.source;
  std::vector<uint8_t> bin_chunk;
  bool has_bin = false;
  if (bytes.size() >= 4 && read_u32(bytes, 0) == kGlbMagic) {
    if (bytes.size() < 20) throw InputError(source, "GLB header", "is truncated");
    if (read_u32(bytes, 4) != 2) throw InputError(source, "GLB header", "is not GLB version 2");
    const size_t total = std::min<size_t>(read_u32(bytes, 8), bytes.size());
    size_t at = 12;
    bool has_json = false;
    while (at + 8 <= total) {
      const uint32_t length = read_u32(bytes, at), type = read_u32(bytes, at + 4);
      if (at + 8 + length > total) throw InputError(source, "GLB chunk", "runs past the end of the file");
      if (type == kChunkJson && !has_json) {
        document.json = parse_json_text(std::string_view(bytes).substr(at + 8, length), source, "GLB JSON chunk");
        has_json = true;
      } else if (type == kChunkBin && !has_bin) {
        bin_chunk.assign(bytes.begin() + at + 8, bytes.begin() + at + 8 + length);
        has_bin = true;
      }
      at += 8 + ((length + 3) & ~3u);
    }
    if (!has_json) throw InputError(source, "GLB chunk", "has no JSON chunk");
  } else {
    document.json = parse_json_text(bytes, source);
  }
  const json& asset = document.json.contains("asset") ? document.json["asset"] : json();
  if (!asset.is_object() || !asset.contains("version") || !asset["version"].is_string() ||
      asset["version"].get<std::string>().rfind("2.", 0) != 0)
    throw InputError(source, "asset.version", "is not a glTF 2.x asset");

  if (document.json.contains("buffers")) {
    const json& buffers = document.json["buffers"];
    if (!buffers.is_array()) throw InputError(source, "buffers", "must be an array");
    for (size_t i = 0; i < buffers.size(); ++i) {
      const std::string field = "buffers[" + std::to_string(i) + "]";
      const json& buffer = buffers[i];
      if (!buffer.is_object()) throw InputError(source, field, "must be an object");
      const auto length_it = buffer.find("byteLength");
      if (length_it == buffer.end() || !length_it->is_number_integer() || length_it->get<int64_t>() < 0)
        throw InputError(source, field + ".byteLength", "must be a whole number of bytes");
      const auto length = static_cast<uint64_t>(length_it->get<int64_t>());
      std::vector<uint8_t> data;
      if (!buffer.contains("uri")) {
        if (i != 0 || !has_bin) throw InputError(source, field, "has no uri and there is no GLB BIN chunk");
        data = bin_chunk;
      } else {
        if (!buffer["uri"].is_string()) throw InputError(source, field + ".uri", "must be a string");
        const std::string uri = buffer["uri"].get<std::string>();
        if (is_data_uri(uri)) {
          data = decode_data_uri(uri, source, field + ".uri");
        } else {
          data = read_external_buffer(document.base_dir, uri, length, source, field + ".uri");
        }
      }
      if (data.size() < length)
        throw InputError(source, field, "holds " + std::to_string(data.size()) +
                                            " bytes, fewer than its byteLength " + std::to_string(length));
      data.resize(length);
      document.buffers.push_back(std::move(data));
    }
  }
  check_views_and_images(document);
  return document;
}

void write_gltf_document(const GltfDocument& document, const fs::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  const bool binary = extension == ".glb" || extension == ".vrm";  // a VRM file is a GLB
  if (!binary && extension != ".gltf")
    throw InputError(path.string(), "", "must end in .glb, .gltf or .vrm");
  json out = document.json;
  const fs::path out_dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  const fs::path base = document.base_dir.empty() ? fs::path(".") : document.base_dir;
  // External files stay where they are; their URIs are rewritten to resolve from out_dir.
  for (const char* kind : {"buffers", "images"}) {
    if (!out.contains(kind)) continue;
    for (size_t i = 0; i < out[kind].size(); ++i) {
      json& item = out[kind][i];
      if (item.contains("uri") && item["uri"].is_string())
        item["uri"] = rebase_uri(item["uri"].get<std::string>(), base, out_dir);
    }
  }
  std::vector<uint8_t> bin;
  if (out.contains("buffers") && !out["buffers"].empty()) {
    json& first = out["buffers"][0];
    if (binary) {
      first.erase("uri");
      bin = document.buffers[0];
    } else if (!first.contains("uri") || document.buffer0_changed) {
      first["uri"] = "data:application/octet-stream;base64," + base64_encode(document.buffers[0]);
    }
  }
  if (binary) {
    // A GLB carries embedded data in its BIN chunk, not in data: URIs (the validator flags
    // those): move data: buffers and images into buffer 0.
    auto append = [&](const std::vector<uint8_t>& bytes) {
      if (!out.contains("buffers") || out["buffers"].empty()) out["buffers"] = json::array({json{{"byteLength", 0}}});
      while (bin.size() % 4) bin.push_back(0);
      const size_t offset = bin.size();
      bin.insert(bin.end(), bytes.begin(), bytes.end());
      out["buffers"][0]["byteLength"] = bin.size();
      return offset;
    };
    for (size_t i = out.contains("buffers") ? out["buffers"].size() : 0; i-- > 1;) {
      const json& buffer = out["buffers"][i];
      if (!buffer.contains("uri") || !is_data_uri(buffer["uri"].get<std::string>())) continue;
      const size_t offset = append(document.buffers[i]);
      for (json& view : out["bufferViews"]) {
        const size_t index = view["buffer"].get<size_t>();
        if (index == i) {
          view["buffer"] = 0;
          view["byteOffset"] = (view.contains("byteOffset") ? view["byteOffset"].get<size_t>() : 0) + offset;
        } else if (index > i) {
          view["buffer"] = index - 1;
        }
      }
      out["buffers"].erase(i);
    }
    if (out.contains("images"))
      for (size_t i = 0; i < out["images"].size(); ++i) {
        json& image = out["images"][i];
        if (!image.contains("uri") || !is_data_uri(image["uri"].get<std::string>())) continue;
        const std::string uri = image["uri"].get<std::string>();
        const std::vector<uint8_t> bytes = decode_data_uri(uri, document.source, "images[" + std::to_string(i) + "].uri");
        const size_t offset = append(bytes);
        if (!out.contains("bufferViews")) out["bufferViews"] = json::array();
        out["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes.size()}});
        image["bufferView"] = out["bufferViews"].size() - 1;
        const size_t colon = uri.find(':'), semicolon = uri.find(';');
        if (!image.contains("mimeType") && semicolon != std::string::npos)
          image["mimeType"] = uri.substr(colon + 1, semicolon - colon - 1);
        image.erase("uri");
      }
  }
  write_file_atomically(path, [&](const fs::path& temp) {
    std::ofstream file(temp, std::ios::binary);
    if (!binary) {
      file << out.dump(2) << "\n";
    } else {
      std::string text = out.dump();
      while (text.size() % 4) text.push_back(' ');
      while (bin.size() % 4) bin.push_back(0);
      std::string glb;
      const uint32_t total = static_cast<uint32_t>(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size()));
      put_u32(glb, kGlbMagic);
      put_u32(glb, 2);
      put_u32(glb, total);
      put_u32(glb, static_cast<uint32_t>(text.size()));
      put_u32(glb, kChunkJson);
      glb += text;
      if (!bin.empty()) {
        put_u32(glb, static_cast<uint32_t>(bin.size()));
        put_u32(glb, kChunkBin);
        glb.append(reinterpret_cast<const char*>(bin.data()), bin.size());
      }
      file << glb;
    }
    if (!file) throw InputError(path.string(), "", "could not be written");
  });
}

}  // namespace gesturegen
