#pragma once
// Recognition when there is no script: PocketSphinx's US-English trigram language model finds
// the words it hears, with their times. The words come in the CMU dictionary's spelling (lower
// case, "i'm"); silences and filler sounds are left out.
//
// The recording is decoded as one utterance, streamed in 1 s pieces (progress after each), so
// memory grows only with what the search keeps per frame, not with a copy per chunk.
#include <vector>

#include "core/speech/sphinx_decoder.h"
#include "core/text/timed_word.h"

namespace gesturegen {

// `samples`: 16 kHz mono. Times are seconds from the first sample, multiples of 0.01 s.
Transcript recognise_speech(SphinxDecoder& decoder, const std::vector<float>& samples,
                            const SpeechProgress& progress = {});

}  // namespace gesturegen
