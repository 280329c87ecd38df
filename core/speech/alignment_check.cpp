#include "core/speech/alignment_check.h"

#include <algorithm>

#include "core/speech/speech_activity.h"

namespace gesturegen {

namespace {

// Each segment's score spread evenly over its frames (PocketSphinx reports a score per
// segment, not per frame), in nats.
std::vector<double> score_per_frame(const std::vector<DecodedSegment>& segments, size_t frames) {
  std::vector<double> per_frame(frames, 0.0);
  for (const DecodedSegment& s : segments) {
    const int length = s.end_frame - s.first_frame;
    if (length <= 0) continue;
    const double share = double(s.acoustic_score) * kNatsPerScoreUnit / length;
    for (int t = std::max(0, s.first_frame); t < s.end_frame && size_t(t) < frames; ++t) per_frame[size_t(t)] = share;
  }
  return per_frame;
}

size_t frames_covered(const std::vector<DecodedSegment>& a, const std::vector<DecodedSegment>& b) {
  int end = 0;
  for (const DecodedSegment& s : a) end = std::max(end, s.end_frame);
  for (const DecodedSegment& s : b) end = std::max(end, s.end_frame);
  return size_t(end);
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto at = values.begin() + std::ptrdiff_t(std::min(values.size() - 1, size_t(q * double(values.size()))));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

void check_silences(const std::vector<DecodedSegment>& path, const std::vector<bool>& speech, AlignmentCheck& check) {
  size_t words_before = 0;
  for (size_t i = 0; i < path.size();) {
    if (!path[i].filler) {
      ++words_before, ++i;
      continue;
    }
    // A stretch: consecutive silence and filler segments.
    const int first = path[i].first_frame;
    int end = first, speech_frames = 0;
    for (; i < path.size() && path[i].filler; ++i) end = path[i].end_frame;
    for (int t = std::max(0, first); t < end && size_t(t) < speech.size(); ++t) speech_frames += speech[size_t(t)];
    const double speech_s = double(speech_frames) / kSpeechFramesPerSecond;
    check.most_speech_in_silence_s = std::max(check.most_speech_in_silence_s, speech_s);
    if (speech_s >= kMostSpeechInSilenceS)
      check.unscripted_speech.push_back({double(first) / kSpeechFramesPerSecond, double(end) / kSpeechFramesPerSecond,
                                         speech_s, words_before});
  }
}

void check_fit(const std::vector<DecodedSegment>& path, const std::vector<DecodedSegment>& phones,
               const Transcript& words, AlignmentCheck& check) {
  const size_t frames = frames_covered(path, phones);
  if (frames == 0) return;
  const std::vector<double> aligned = score_per_frame(path, frames), free = score_per_frame(phones, frames);
  // shortfall of window w = mean over frames [w, w + window) of free − aligned.
  const size_t window = std::min(frames, size_t(kFitWindowFrames));
  std::vector<double> shortfall(frames - window + 1);
  double sum = 0;
  for (size_t t = 0; t < window; ++t) sum += free[t] - aligned[t];
  shortfall[0] = sum / double(window);
  for (size_t w = 1; w < shortfall.size(); ++w) {
    sum += (free[w + window - 1] - aligned[w + window - 1]) - (free[w - 1] - aligned[w - 1]);
    shortfall[w] = sum / double(window);
  }
  check.reference_shortfall_nats = percentile(shortfall, 0.10);
  // Regions: runs of windows over the limit, reported as the frames they cover; runs less than
  // a window apart are one region (one stretch of misfit, however its windows wobble).
  for (size_t w = 0; w < shortfall.size(); ++w) {
    const double excess = shortfall[w] - check.reference_shortfall_nats;
    check.worst_excess_nats = std::max(check.worst_excess_nats, excess);
    if (excess <= kMostFitExcessNats) continue;
    const double start_s = double(w) / kSpeechFramesPerSecond, end_s = double(w + window) / kSpeechFramesPerSecond;
    if (!check.misfits.empty() && start_s <= check.misfits.back().end_s) {
      check.misfits.back().end_s = end_s;
      check.misfits.back().excess_nats = std::max(check.misfits.back().excess_nats, excess);
    } else {
      check.misfits.push_back({start_s, end_s, excess, 0, 0});
    }
  }
  for (Misfit& misfit : check.misfits) {
    misfit.first_word = words.size();
    for (size_t k = 0; k < words.size(); ++k) {
      if (words[k].end_s <= misfit.start_s || words[k].start_s >= misfit.end_s) continue;
      misfit.first_word = std::min(misfit.first_word, k);
      misfit.end_word = k + 1;
    }
    if (misfit.first_word == words.size()) misfit.first_word = misfit.end_word = 0;
  }
}

}  // namespace

AlignmentCheck check_alignment(const std::vector<DecodedSegment>& path, const std::vector<DecodedSegment>& phones,
                               const std::vector<bool>& speech, const Transcript& words) {
  AlignmentCheck check;
  check.speech_s = double(std::count(speech.begin(), speech.end(), true)) / kSpeechFramesPerSecond;
  check.too_little_speech = check.speech_s < kLeastSpeechPerWordS * double(words.size());
  check_silences(path, speech, check);
  check_fit(path, phones, words, check);
  return check;
}

AlignmentCheck check_alignment(SphinxDecoder& decoder, const std::vector<float>& samples,
                               const ScriptAlignment& alignment, const SpeechProgress& progress) {
  decoder.use_phone_loop();
  const DecodeResult phones = decoder.decode(samples, "checking the fit", progress);
  Transcript words;
  for (const AlignedWord& w : alignment.words) words.push_back(w.timed);
  return check_alignment(alignment.path, phones.segments, speech_frames(samples), words);
}

}  // namespace gesturegen
