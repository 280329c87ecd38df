#pragma once
// Text for the dictionary benchmark: what a TED-sized memory holds and what generation asks it.
// A static memory's keys are the query encoder's outputs for the text of every training segment
// (34-frame word windows at stride 10), and generation queries the text of new speech's units
// (stride 30). Random unit vectors would be no stand-in: in 128 dimensions they have no
// neighbourhood structure at all, the one case where no approximate index can beat a full scan
// (docs/model.md has the numbers), while windows of speech share words with their neighbours.
//
// The word stream: words drawn from a Zipf-distributed vocabulary (5,000 words, exponent 1.1, as
// word frequencies in speech fall off), each held for 3–9 frames at 15 fps (0.2–0.6 s), with a
// pause of 3–15 frames before 12 % of the words. Deterministic in `seed`.
#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "core/model/dictionary_network.h"
#include "core/text/timed_word.h"

namespace gesturegen {

// One word per frame (kPadToken in pauses), `frames` long.
std::vector<std::string> speech_word_stream(int64_t frames, uint64_t seed);

// The same stream as a timed transcript of `seconds` of speech (15 fps frames): each run of
// frames holding one word becomes that word, timed from its first frame to the end of its last.
Transcript speech_transcript(double seconds, uint64_t seed);

// The hashed text features (count × 384) of `count` 34-frame windows of a fresh stream, the
// window i starting at frame i · stride.
torch::Tensor speech_text_features(int64_t count, int64_t stride, uint64_t seed);

// Fills the dictionary's keys with its own query encoder's keys of a TED-like training text
// (stride 10, seed `seed`), as a static memory built from that text holds them; every slot is
// marked written (kUnknownWriter), so none is left out as never written.
void fill_with_speech_keys(DictionaryNetworkImpl& dictionary, uint64_t seed);

}  // namespace gesturegen
