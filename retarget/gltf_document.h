#pragma once
// A glTF 2.0 asset held as its JSON plus the bytes of every buffer, read from .gltf (embedded
// data: URIs or external files) or .glb, and written back to either form. Edits happen on the
// JSON, so everything this code does not touch — meshes, skins, materials, textures, other
// animations, extensions, extras — goes out exactly as it came in (tinygltf would decode and
// re-encode images and drop what it does not model, hence this small container layer).
//
// Writing .glb: buffer 0 becomes the BIN chunk (its uri, if any, is dropped).
// Writing .gltf: buffer 0 is written as a data: URI when it came from a BIN chunk or was changed;
// external files the asset refers to stay where they are and their relative URIs are rewritten
// so they still resolve from the output's folder.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gesturegen {

struct GltfDocument {
  nlohmann::json json;
  std::vector<std::vector<uint8_t>> buffers;  // the bytes of json["buffers"][i]
  std::filesystem::path base_dir;             // folder relative URIs resolve from
  std::string source;                         // the file it was read from, for messages
  bool buffer0_changed = false;

  // Appends `bytes` to buffer 0 (created when the asset has none), 4-byte aligned, adds a
  // bufferView over them and returns its index.
  int append_buffer_view(const std::vector<uint8_t>& bytes);
};

// Throws InputError naming the file (and field) for a missing/unreadable file, a bad GLB header
// or chunk, invalid JSON, a glTF version other than 2.x, or a buffer whose data is missing or
// shorter than its byteLength.
GltfDocument read_gltf_document(const std::filesystem::path& path);

// Writes .glb (or .vrm, a GLB) or .gltf by the extension of `path` (atomically). Throws InputError for another
// extension.
void write_gltf_document(const GltfDocument& document, const std::filesystem::path& path);

// RFC 4648 base64, as glTF data: URIs use it.
std::string base64_encode(const std::vector<uint8_t>& bytes);
std::vector<uint8_t> base64_decode(const std::string& text, const std::string& source,
                                   const std::string& field);

}  // namespace gesturegen
