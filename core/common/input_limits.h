#pragma once
// Limits that protect the machine from hostile or broken input files (docs/robustness.md).
// Every reader of outside data checks what a file declares (counts, lengths, offsets, depth)
// against these and against the file's real size *before* it allocates or recurses, so a
// 64-byte file can never ask for gigabytes, and a deeply nested one can never overflow the stack.
// Each limit lies far beyond anything a real file of that kind holds.
#include <cstddef>
#include <cstdint>

namespace gesturegen::limits {

// Whole files read into memory (text formats, glTF buffers). Bounds what a FIFO or /dev/zero
// passed as a file name can make us read.
constexpr std::uint64_t kMaxFileBytes = std::uint64_t{1} << 30;  // 1 GiB

// JSON documents (clips, transcripts, bone maps, configs, studies, answers, glTF JSON, the
// safetensors header). A parsed document takes up to ~16× its text in memory; 128 MiB of clip
// JSON is ~10 hours of 15 fps gestures.
constexpr std::uint64_t kMaxJsonBytes = std::uint64_t{128} << 20;
// Nesting of arrays and objects. Our formats nest at most 5 deep (a clip's dir_vecs); glTF
// extras a little more. Deeper input would only make recursive code (printing a value in an
// error message, for one) overflow the stack.
constexpr int kMaxJsonDepth = 64;

// Speech: what load_audio decodes, in seconds at the file's own rate. Two hours of 48 kHz audio
// are ~700 MB of float samples before resampling.
constexpr double kMaxAudioSeconds = 2.0 * 3600.0;

// Skeletons: how deep joints nest (a joint inside a joint …) in a BVH hierarchy or a glTF node
// tree (real rigs: under 100), the BVH joint count, and the length of a motion once resampled to
// the clip's frame rate.
constexpr int kMaxJointDepth = 256;  // BVH hierarchies and glTF node trees
constexpr int kMaxBvhJoints = 10000;
constexpr double kMaxMotionSeconds = 4.0 * 3600.0;

}  // namespace gesturegen::limits
