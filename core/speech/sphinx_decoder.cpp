#include "core/speech/sphinx_decoder.h"

#include <pocketsphinx.h>
#include <sphinxbase/fsg_model.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace gesturegen {

struct SphinxDecoder::Handles {
  cmd_ln_t* config = nullptr;
  ps_decoder_t* decoder = nullptr;
  ~Handles() {
    if (decoder) ps_free(decoder);
    if (config) cmd_ln_free_r(config);
  }
};

namespace {

constexpr const char* kChainSearch = "gesturegen-chain";
constexpr const char* kLanguageModelSearch = "gesturegen-lm";
constexpr const char* kPhoneLoopSearch = "gesturegen-phones";
// Probability of an optional silence at each point of the chain. Pauses between words are
// common in speech, so this is far above PocketSphinx's -silprob default (0.005) that tunes it
// for recognition; measured on real speech against MFA, 0.1 gave the smallest boundary errors.
constexpr float kChainSilenceProbability = 0.1f;
// PocketSphinx's default beams (-beam/-pbeam 1e-48, -wbeam 7e-29).
constexpr double kDefaultBeam = 1e-48, kDefaultWordBeam = 7e-29;

// "word(2)" → "word".
std::string base_word(const char* word) {
  std::string w = word ? word : "";
  const size_t paren = w.find('(');
  if (paren != std::string::npos && paren > 0 && w.back() == ')') w.resize(paren);
  return w;
}

// PocketSphinx's fillers are spelled <sil>, <s>, </s>, [NOISE], [SPEECH], ++NOISE++ …; no
// dictionary word starts like that.
bool is_filler(const std::string& word) { return word.empty() || word[0] == '<' || word[0] == '[' || word[0] == '+'; }

std::vector<int16_t> to_pcm16(const std::vector<float>& samples) {
  std::vector<int16_t> pcm(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    const float clipped = std::clamp(samples[i], -1.f, 1.f);
    pcm[i] = static_cast<int16_t>(std::lrint(clipped * 32767.f));
  }
  return pcm;
}

}  // namespace

SphinxDecoder::SphinxDecoder(const SpeechModel& model) : handles_(std::make_unique<Handles>()), model_(model) {
  const std::string hmm = model.acoustic_model.string(), dict = model.dictionary.string();
  handles_->config = cmd_ln_init(nullptr, ps_args(), TRUE, "-hmm", hmm.c_str(), "-dict", dict.c_str(),
                                 "-remove_silence", "no", "-allphone_ci", "yes", "-logfn", "/dev/null", nullptr);
  if (!handles_->config) throw std::runtime_error("PocketSphinx refused its configuration");
  handles_->decoder = ps_init(handles_->config);
  if (!handles_->decoder)
    throw std::runtime_error("PocketSphinx could not load the speech model in " + model.acoustic_model.string());
}

SphinxDecoder::~SphinxDecoder() = default;

bool SphinxDecoder::has_word(const std::string& key) const {
  char* phones = ps_lookup_word(handles_->decoder, key.c_str());
  if (!phones) return false;
  ckd_free(phones);
  return true;
}

std::vector<std::string> SphinxDecoder::pronunciations(const std::string& key) const {
  std::vector<std::string> out;
  for (int alternative = 1;; ++alternative) {
    const std::string name = alternative == 1 ? key : key + "(" + std::to_string(alternative) + ")";
    char* phones = ps_lookup_word(handles_->decoder, name.c_str());
    if (!phones) break;
    out.emplace_back(phones);
    ckd_free(phones);
  }
  return out;
}

void SphinxDecoder::add_word(const std::string& key, const std::string& cmu_phones) {
  if (ps_add_word(handles_->decoder, key.c_str(), cmu_phones.c_str(), FALSE) < 0)
    throw std::runtime_error("PocketSphinx refused the pronunciation '" + cmu_phones + "' of '" + key + "'");
}

void SphinxDecoder::set_beams(double beam, double word_beam) {
  cmd_ln_set_float_r(handles_->config, "-beam", beam);
  cmd_ln_set_float_r(handles_->config, "-pbeam", beam);
  cmd_ln_set_float_r(handles_->config, "-wbeam", word_beam);
}

void SphinxDecoder::use_word_chain(const std::vector<std::string>& keys, double beam) {
  ps_decoder_t* ps = handles_->decoder;
  set_beams(beam, beam);
  // States 0 … n: word i leads from state i to state i + 1.
  fsg_model_t* fsg = fsg_model_init(kChainSearch, ps_get_logmath(ps), 1.0f, int(keys.size()) + 1);
  fsg->start_state = 0;
  fsg->final_state = int(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    const int word_id = fsg_model_word_add(fsg, keys[i].c_str());
    fsg_model_trans_add(fsg, int(i), int(i) + 1, 0, word_id);
  }
  fsg_model_add_silence(fsg, "<sil>", -1, kChainSilenceProbability);  // -1: at every state
  const int status = ps_set_fsg(ps, kChainSearch, fsg);
  fsg_model_free(fsg);  // the search keeps its own reference
  if (status < 0 || ps_set_search(ps, kChainSearch) < 0)
    throw std::runtime_error("PocketSphinx could not build the alignment grammar");
}

void SphinxDecoder::use_language_model() {
  ps_decoder_t* ps = handles_->decoder;
  if (!language_model_loaded_) {
    set_beams(kDefaultBeam, kDefaultWordBeam);
    if (ps_set_lm_file(ps, kLanguageModelSearch, model_.language_model.string().c_str()) < 0)
      throw std::runtime_error("PocketSphinx could not load the language model " + model_.language_model.string());
    language_model_loaded_ = true;
  }
  if (ps_set_search(ps, kLanguageModelSearch) < 0) throw std::runtime_error("PocketSphinx could not switch to recognition");
}

void SphinxDecoder::use_phone_loop() {
  ps_decoder_t* ps = handles_->decoder;
  if (!phone_loop_loaded_) {
    set_beams(kDefaultBeam, kDefaultBeam);
    if (ps_set_allphone(ps, kPhoneLoopSearch, nullptr) < 0)
      throw std::runtime_error("PocketSphinx could not build the phone loop");
    phone_loop_loaded_ = true;
  }
  if (ps_set_search(ps, kPhoneLoopSearch) < 0) throw std::runtime_error("PocketSphinx could not switch to the phone loop");
}

DecodeResult SphinxDecoder::decode(const std::vector<float>& samples, const std::string& stage,
                                   const SpeechProgress& progress) {
  ps_decoder_t* ps = handles_->decoder;
  const std::vector<int16_t> pcm = to_pcm16(samples);
  if (progress) progress(0.0, stage);
  if (ps_start_utt(ps) < 0) throw std::runtime_error("PocketSphinx could not start an utterance");
  if (ps_process_raw(ps, pcm.data(), pcm.size(), FALSE, TRUE) < 0)
    throw std::runtime_error("PocketSphinx failed while " + stage);
  if (ps_end_utt(ps) < 0) throw std::runtime_error("PocketSphinx could not finish the utterance");
  if (progress) progress(1.0, stage);

  DecodeResult result;
  int32 score = 0;
  result.reached_end = ps_get_hyp(ps, &score) != nullptr;
  if (!result.reached_end) return result;
  for (ps_seg_t* seg = ps_seg_iter(ps); seg; seg = ps_seg_next(seg)) {
    int first = 0, last = 0;
    ps_seg_frames(seg, &first, &last);
    DecodedSegment s;
    s.word = base_word(ps_seg_word(seg));
    s.first_frame = first;
    s.end_frame = last + 1;
    s.filler = is_filler(s.word);
    int32 acoustic = 0, language = 0, backoff = 0;
    ps_seg_prob(seg, &acoustic, &language, &backoff);
    s.acoustic_score = acoustic;
    result.segments.push_back(std::move(s));
  }
  return result;
}

}  // namespace gesturegen
