#pragma once
// Which 10 ms frames of a recording carry speech, judged by loudness alone: the acoustic model
// is not asked, so the answer is the same for the built-in voice (which PocketSphinx's model
// fits poorly) and for real speech. The alignment check (alignment_check.h) uses it to find
// speech that an alignment left to silence.
//
// A frame is the PocketSphinx frame of the same index: samples [160·t, 160·t + 400) at 16 kHz
// (25 ms, every 10 ms). Its level is the mean power of those samples in dB re full scale. The
// recording's quiet level is its 10th-percentile frame, its loud level its 99th-percentile
// frame; a frame is speech when it is louder than both
//   • halfway (in dB) from the quiet level to the loud level, and
//   • 35 dB below the loud level (so a recording with digital silence between words — the
//     voice — does not count breaths and reverberation tails 60 dB down as speech).
// A recording whose loud and quiet levels lie within 10 dB of each other has no frame of speech
// by this measure (constant noise or constant silence: nothing stands out).
#include <vector>

namespace gesturegen {

// `samples`: 16 kHz mono. One entry per 10 ms frame (samples.size() / 160 of them).
std::vector<bool> speech_frames(const std::vector<float>& samples);

}  // namespace gesturegen
