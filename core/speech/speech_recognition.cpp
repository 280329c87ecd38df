#include "core/speech/speech_recognition.h"

#include <algorithm>

#include "core/audio/audio_io.h"
#include "core/speech/speech_activity.h"

namespace gesturegen {

namespace {

constexpr size_t kSamplesPerFrame = kModelSampleRate / kSpeechFramesPerSecond;  // 160

}  // namespace

std::vector<size_t> recognition_cuts(const std::vector<bool>& speech) {
  const size_t least = size_t(kLeastPieceS * kSpeechFramesPerSecond), most = size_t(kMostPieceS * kSpeechFramesPerSecond);
  std::vector<size_t> cuts;
  for (size_t start = 0; speech.size() - start > most;) {
    // The longest run of non-speech frames that begins in [start + least, start + most); the
    // cut goes in its middle. With no pause at all, the piece ends at the middle of the range.
    size_t best_first = 0, best_length = 0;
    for (size_t t = start + least; t < start + most;) {
      if (speech[t]) {
        ++t;
        continue;
      }
      size_t end = t;
      while (end < speech.size() && !speech[end]) ++end;
      if (end - t > best_length) best_first = t, best_length = end - t;
      t = end;
    }
    const size_t cut = best_length ? best_first + best_length / 2 : start + (least + most) / 2;
    cuts.push_back(cut);
    start = cut;
  }
  return cuts;
}

Transcript recognise_speech(SphinxDecoder& decoder, const std::vector<float>& samples, const SpeechProgress& progress) {
  decoder.use_language_model();
  const std::vector<bool> speech = speech_frames(samples);
  std::vector<size_t> bounds = recognition_cuts(speech);
  bounds.insert(bounds.begin(), 0);
  Transcript words;
  if (progress) progress(0.0, "recognising");
  for (size_t k = 0; k < bounds.size(); ++k) {
    const size_t first = bounds[k] * kSamplesPerFrame;
    const size_t end = k + 1 < bounds.size() ? bounds[k + 1] * kSamplesPerFrame : samples.size();
    // A piece with no frame of speech is not searched: on digital silence the batch cepstral
    // mean leaves nothing but the search still ends in a word (measured: "dog" on 2 s of zeros).
    const auto piece_speech_first = speech.begin() + std::ptrdiff_t(std::min(bounds[k], speech.size()));
    const auto piece_speech_end = speech.begin() + std::ptrdiff_t(std::min(end / kSamplesPerFrame, speech.size()));
    if (std::find(piece_speech_first, piece_speech_end, true) == piece_speech_end) {
      if (progress) progress(double(end) / double(samples.size()), "recognising");
      continue;
    }
    const std::vector<float> piece(samples.begin() + std::ptrdiff_t(first), samples.begin() + std::ptrdiff_t(end));
    const DecodeResult decoded = decoder.decode(piece, "recognising", {});
    const double offset_s = double(bounds[k]) / kSpeechFramesPerSecond;
    for (const DecodedSegment& segment : decoded.segments)
      if (!segment.filler) words.push_back({segment.word, offset_s + segment.start_s(), offset_s + segment.end_s()});
    if (progress) progress(double(end) / double(samples.size()), "recognising");
  }
  return words;
}

}  // namespace gesturegen
