#include "core/speech/speech_recognition.h"

namespace gesturegen {

Transcript recognise_speech(SphinxDecoder& decoder, const std::vector<float>& samples, const SpeechProgress& progress) {
  decoder.use_language_model();
  const DecodeResult decoded = decoder.decode(samples, /*whole_recording=*/false, "recognising", progress);
  Transcript words;
  for (const DecodedSegment& segment : decoded.segments)
    if (!segment.filler) words.push_back({segment.word, segment.start_s(), segment.end_s()});
  return words;
}

}  // namespace gesturegen
