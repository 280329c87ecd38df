#pragma once
// 64-bit FNV-1a (Fowler–Noll–Vo), the fixed hash of the text featuriser. Unlike std::hash it is
// the same on every platform, compiler and run, so features (and models trained on them) travel.
#include <cstdint>
#include <string_view>

namespace gesturegen {

constexpr uint64_t kFnv1a64OffsetBasis = 14695981039346656037ull;  // 0xcbf29ce484222325
constexpr uint64_t kFnv1a64Prime = 1099511628211ull;                // 0x100000001b3

// Continues a hash over `bytes` (start from kFnv1a64OffsetBasis): for each byte,
// hash = (hash XOR byte) × prime, modulo 2^64.
constexpr uint64_t fnv1a_64(std::string_view bytes, uint64_t hash = kFnv1a64OffsetBasis) {
  for (const char c : bytes) hash = (hash ^ static_cast<unsigned char>(c)) * kFnv1a64Prime;
  return hash;
}

}  // namespace gesturegen
