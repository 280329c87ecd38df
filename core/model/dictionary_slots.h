#pragma once
// What a dictionary slot's slot_clip holds besides a clip index (torch-free, so the model file's
// readers share it: the dictionary network and the inference runtime): a slot never written,
// and one written before model files recorded who wrote a slot (such a file loads with every
// slot marked so: all may answer).
#include <cstdint>

namespace gesturegen {

constexpr int64_t kNeverWritten = -1;
constexpr int64_t kUnknownWriter = -2;

}  // namespace gesturegen
