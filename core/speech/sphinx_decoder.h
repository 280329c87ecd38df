#pragma once
// One CMU PocketSphinx (5prealpha, Debian 12) decoder over the US-English model: the only file
// that includes PocketSphinx's headers. Speech is 16 kHz mono (the project's audio front end,
// load_audio, delivers that from any file); PocketSphinx looks at it in frames of 10 ms, so every
// time it reports is a multiple of 0.01 s.
//
// Settings that differ from PocketSphinx's defaults, and why:
//   -remove_silence no   PocketSphinx 5prealpha drops the frames its voice-activity detector
//                        calls silence before searching; the frame numbers it then reports skip
//                        over the dropped frames, so every time after a long pause came out
//                        early (measured: 0.34 s late in the last 12 s of a 62 s recording).
//   -allphone_ci yes     the phone loop (use_phone_loop) uses the 42 context-independent phones:
//                        with every triphone it needed 1.3 GB and minutes per minute of audio.
//   -logfn /dev/null     its progress chatter would flood the CLI's output.
// Beams are set per search (use_word_chain takes one; the others use PocketSphinx's defaults).
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/speech/speech_model.h"

namespace gesturegen {

constexpr int kSpeechFramesPerSecond = 100;  // PocketSphinx's frame rate (10 ms frames)

// fraction in [0, 1] of the current pass; stage names the pass ("aligning", "recognising").
using SpeechProgress = std::function<void(double fraction, const std::string& stage)>;

struct DecodedSegment {
  std::string word;     // dictionary word, without PocketSphinx's "(2)" alternative marks
  int first_frame = 0;  // 10 ms frames from the first sample, inclusive
  int end_frame = 0;    // exclusive
  bool filler = false;  // silence, breath or noise (<sil>, [NOISE], …), not a word
  // How well the frames fit the segment's sounds: PocketSphinx's acoustic log-likelihood of
  // the segment (natural log × 1/(1024 · ln 1.0001), about 0.1 nats per unit; higher is better).
  int acoustic_score = 0;
  double start_s() const { return double(first_frame) / kSpeechFramesPerSecond; }
  double end_s() const { return double(end_frame) / kSpeechFramesPerSecond; }
};

struct DecodeResult {
  bool reached_end = false;  // the search found a path through the whole grammar
  std::vector<DecodedSegment> segments;
};

class SphinxDecoder {
 public:
  // Loads the acoustic model and dictionary (about a second). Throws std::runtime_error when
  // PocketSphinx cannot load them.
  explicit SphinxDecoder(const SpeechModel& model);
  ~SphinxDecoder();
  SphinxDecoder(const SphinxDecoder&) = delete;
  SphinxDecoder& operator=(const SphinxDecoder&) = delete;

  // Whether `key` (lower case, as the CMU dictionary spells words) has a pronunciation.
  bool has_word(const std::string& key) const;
  // Adds `key` with CMU phones ("HH AH L OW"), for grammars built after this call. Throws
  // std::runtime_error when refused.
  void add_word(const std::string& key, const std::string& cmu_phones);
  // The phones of every pronunciation of `key` known to the dictionary ("key", "key(2)", …).
  std::vector<std::string> pronunciations(const std::string& key) const;

  // Next decodes follow this grammar: the keys in order, each once, with optional silence and
  // filler sounds before, between and after them. Every key must have a pronunciation. `beam`
  // (a probability ratio, e.g. 1e-80) prunes paths that far below the best one.
  void use_word_chain(const std::vector<std::string>& keys, double beam);
  // Next decodes recognise freely with the trigram language model (loaded on first use).
  void use_language_model();
  // Next decodes find the best sequence of context-independent phones, any phone after any
  // other with no language model (PocketSphinx's allphone search, unconstrained): the segments
  // are phones ("AH", "SIL", …), and their acoustic scores are about the best the acoustic
  // model gives the audio with no words imposed, the yardstick an alignment is measured against
  // (alignment_check.h).
  void use_phone_loop();

  // Decodes `samples` (16 kHz mono, nominally in [-1, 1]) as one utterance, the cepstral mean
  // taken over all of them before the search (PocketSphinx's batch normalisation: measured
  // better than its running mean for alignment, 97.8 % vs 95.8 % of boundaries within 100 ms
  // of MFA's, and for recognition, 33.8 % vs 43.8 % word error rate). PocketSphinx searches all
  // frames in one call, so `progress` hears of the start and the end only.
  DecodeResult decode(const std::vector<float>& samples, const std::string& stage, const SpeechProgress& progress);

 private:
  struct Handles;
  std::unique_ptr<Handles> handles_;
  SpeechModel model_;
  bool language_model_loaded_ = false;
  bool phone_loop_loaded_ = false;
  void set_beams(double beam, double word_beam);
};

}  // namespace gesturegen
