#pragma once
// Does a script belong to the recording it was aligned to? The aligner (script_alignment.h)
// places any script it can fit at all, so its result is checked with signals that work for real
// speech and for the built-in voice alike (free recognition does not: PocketSphinx's model hears
// only a few words of the espeak-ng voice, so a check against it rejected correct scripts):
//
//   • Speech left to silence. A stretch the alignment gives to silence and filler sounds that
//     holds kMostSpeechInSilenceS or more of speech (loud frames, speech_activity.h) is speech
//     the script lacks: a sentence missing from the script often ends up there.
//   • Words that do not fit the sound. For every 10 ms frame, the acoustic score the alignment
//     gives it is compared with the best score any sequence of phones gets (a phone loop:
//     SphinxDecoder::use_phone_loop), which no script constrains. The shortfall, averaged over
//     kFitWindowFrames, is low where the script's words are what was said and high where the
//     alignment had to lay words over other sounds (words the audio lacks squeezed into a
//     pause, a script that drifts because words are missing). Noise, reverb and synthetic
//     voices raise it everywhere, so it is measured from the recording's own best-fitting
//     windows (their 10th percentile): a window more than kMostFitExcessNats above that is a
//     misfit. (The median is no reference: a script that drifts misfits most of the recording.)
//   • Words with no speech at all. A recording with less than kLeastSpeechPerWordS of speech
//     per script word (silence, a constant hum) cannot hold the script.
//
// Measured (docs/transcription.md): correct scripts — the BEAT sample clean, at 20 and 10 dB
// SNR, band-limited to 300–3400 Hz, reverberant, 30 dB quieter; the espeak-ng voice at four
// rates and voices, noisy, band-limited, reverberant; flite's voices — at most 0.47 s of speech
// in one silence and at most 3.9 nats of excess (BEAT at 10 dB SNR; 2.8 clean); every
// mismatched script the search could still fit (a sentence or 11, 15 or 50 words missing at the
// start, middle or end, 5 words inserted) 1.5 s or more, or 5.4 nats or more. The thresholds
// lie between.
#include <cstddef>
#include <vector>

#include "core/speech/script_alignment.h"
#include "core/speech/sphinx_decoder.h"
#include "core/text/timed_word.h"

namespace gesturegen {

constexpr double kMostSpeechInSilenceS = 1.0;
constexpr int kFitWindowFrames = 100;  // 1 s
constexpr double kMostFitExcessNats = 4.7;
constexpr double kLeastSpeechPerWordS = 0.05;

// A stretch of silence and fillers in the alignment, with the speech it holds.
struct UnscriptedSpeech {
  double start_s = 0, end_s = 0;  // the stretch (seconds from the first sample)
  double speech_s = 0;            // seconds of speech frames in it
  size_t words_before = 0;        // script words aligned before it (it follows word words_before − 1)
};

// Where the script's words fit the sound far worse than usual.
struct Misfit {
  double start_s = 0, end_s = 0;      // seconds from the first sample
  double excess_nats = 0;             // the worst window's shortfall above the reference, nats per frame
  size_t first_word = 0, end_word = 0;  // script words [first_word, end_word) overlapping it (none: equal)
};

struct AlignmentCheck {
  double speech_s = 0;                  // seconds of speech frames in the whole recording
  double most_speech_in_silence_s = 0;  // the largest speech_s of any silence stretch
  double reference_shortfall_nats = 0;  // the 10th-percentile window shortfall, nats per frame
  double worst_excess_nats = 0;         // the largest window shortfall above the reference
  bool too_little_speech = false;       // less than kLeastSpeechPerWordS per script word
  std::vector<UnscriptedSpeech> unscripted_speech;  // stretches over kMostSpeechInSilenceS
  std::vector<Misfit> misfits;                       // regions over kMostFitExcessNats
  bool matches() const { return !too_little_speech && unscripted_speech.empty() && misfits.empty(); }
};

// `path`: the alignment's segments in order (words and fillers, DecodeResult::segments of the
// word chain); `phones`: the phone loop's segments over the same samples; `speech`:
// speech_frames of the samples; `words`: the script's words with their aligned times (named in
// Misfit::first_word/end_word, counted for too_little_speech). Frames that a segment list does
// not cover score 0 in it.
AlignmentCheck check_alignment(const std::vector<DecodedSegment>& path, const std::vector<DecodedSegment>& phones,
                               const std::vector<bool>& speech, const Transcript& words);

// The check of a complete alignment of `samples` (16 kHz mono): runs the phone loop over them
// (about as long as the alignment took; progress as "checking the fit") and finds their speech
// frames, then checks as above.
AlignmentCheck check_alignment(SphinxDecoder& decoder, const std::vector<float>& samples,
                               const ScriptAlignment& alignment, const SpeechProgress& progress = {});

// PocketSphinx's acoustic scores are natural logs in units of 1024 · ln(1.0001) (log base
// 1.0001, shifted right by 10 bits).
constexpr double kNatsPerScoreUnit = 1024 * 9.9995000333e-5;

}  // namespace gesturegen
