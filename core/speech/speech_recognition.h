#pragma once
// Recognition when there is no script: PocketSphinx's US-English trigram language model finds
// the words it hears, with their times. The words come in the CMU dictionary's spelling (lower
// case, "i'm"); silences and filler sounds are left out.
//
// The recording is cut into pieces of kLeastPieceS to kMostPieceS, each cut in the middle of
// the longest pause (non-speech frames, speech_activity.h) in that range, and each piece is
// decoded as one utterance with its cepstral mean taken over the whole piece (PocketSphinx's
// batch normalisation). Measured on the BEAT sample (62 s) against its MFA words: 31.8 % word
// error rate in pieces of about 20 s, 33.8 % as one utterance, 43.8 % streamed with the running
// mean, 36.8 % in pieces of about 6 s (too little speech for a good mean). Progress is reported
// after each piece; memory holds one piece's search. A piece without a frame of speech (by
// loudness) is not searched, so silence gives no words.
#include <vector>

#include "core/speech/sphinx_decoder.h"
#include "core/text/timed_word.h"

namespace gesturegen {

constexpr double kLeastPieceS = 10.0, kMostPieceS = 30.0;

// `samples`: 16 kHz mono. Times are seconds from the first sample, multiples of 0.01 s.
Transcript recognise_speech(SphinxDecoder& decoder, const std::vector<float>& samples,
                            const SpeechProgress& progress = {});

// Where recognise_speech cuts `speech` (speech_frames of the recording): the first frame of
// every piece after the first, in order. A recording of at most kMostPieceS is one piece.
std::vector<size_t> recognition_cuts(const std::vector<bool>& speech);

}  // namespace gesturegen
