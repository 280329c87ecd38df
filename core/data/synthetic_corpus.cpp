#include "core/data/synthetic_corpus.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/audio/voice.h"
#include "core/text/transcript_io.h"

namespace gesturegen {

namespace {

constexpr double kPaddingS = 0.3;

std::string normalised(const std::string& word) {
  std::string out;
  for (unsigned char c : word)
    if (std::isalnum(c) || c == '\'') out += static_cast<char>(std::tolower(c));
  return out;
}

// Pairs the voice's words with the generated ones, in order (the voice may skip or fold words;
// an unmatched spoken word gets the function class).
std::vector<GestureWord> align_words(const Transcript& spoken, const std::vector<SyntheticWord>& generated,
                                     const std::vector<double>& energy) {
  std::vector<GestureWord> words;
  size_t next = 0;
  for (const TimedWord& w : spoken) {
    GestureWord g;
    g.start_s = w.start_s;
    g.end_s = w.end_s;
    g.word = {normalised(w.word), WordClass::Function, 0};
    for (size_t k = next; k < std::min(generated.size(), next + 3); ++k)
      if (generated[k].text == g.word.text) {
        g.word = generated[k];
        next = k + 1;
        break;
      }
    const int first = static_cast<int>(std::ceil(w.start_s * 15.0));
    const int last = static_cast<int>(std::floor(std::min(w.end_s, w.start_s + 0.3) * 15.0));
    for (int f = std::max(0, first); f <= last && f < static_cast<int>(energy.size()); ++f)
      g.energy = std::max(g.energy, energy[f]);
    words.push_back(g);
  }
  return words;
}

std::string clip_name(int index) {
  char name[32];
  std::snprintf(name, sizeof name, "synth_%05d", index);
  return name;
}

}  // namespace

SyntheticClip synthesise_clip(uint64_t seed, int index, const SpeakerStyle& speaker, bool synonyms) {
  SyntheticRandom random = SyntheticRandom::stream(seed, 2, static_cast<uint64_t>(index));
  std::vector<SyntheticWord> generated;
  std::string text;
  const int sentences = 2 + random.below(3);
  for (int s = 0; s < sentences; ++s) {
    // The same random draws either way, so a synonym corpus says the same sentences in other words.
    const SyntheticSentence sentence = synonyms ? with_synonyms(generate_sentence(random)) : generate_sentence(random);
    generated.insert(generated.end(), sentence.words.begin(), sentence.words.end());
    text += (s ? " " : "") + sentence.text();
  }
  const SpokenText spoken = speak(text, speaker.voice);

  SyntheticClip result;
  result.name = clip_name(index);
  const size_t pad = static_cast<size_t>(kPaddingS * kModelSampleRate);
  result.audio.sample_rate = kModelSampleRate;
  result.audio.samples.assign(pad, 0.0f);
  result.audio.samples.insert(result.audio.samples.end(), spoken.audio.samples.begin(), spoken.audio.samples.end());
  result.audio.samples.insert(result.audio.samples.end(), pad, 0.0f);
  for (TimedWord w : spoken.transcript) {
    w.start_s += kPaddingS;
    w.end_s += kPaddingS;
    result.transcript.push_back(w);
  }

  const int frames = static_cast<int>(std::floor(result.audio.duration_s() * 15.0));
  const std::vector<double> energy = frame_energy(result.audio.samples, frames);
  const std::vector<GestureWord> words = align_words(result.transcript, generated, energy);
  const GestureTrack track = synthesise_gestures(words, frames, speaker, random);

  Clip& clip = result.clip;
  clip.fps = 15.0;
  clip.frame = CoordinateFrame::Dataset;
  clip.dir_vecs = track.dir_vecs;
  clip.audio = AudioReference{result.name + ".wav", 0.0};
  clip.transcript = result.transcript;
  nlohmann::json phrases = nlohmann::json::array();
  for (const GesturePhrase& p : track.phrases) phrases.push_back(p.to_json());
  nlohmann::json classes = nlohmann::json::array();
  for (const GestureWord& w : words) classes.push_back(word_class_name(w.word.word_class));
  clip.provenance = {{"source", "synthetic"}, {"seed", seed},      {"clip", index},       {"speaker", speaker.id},
                     {"text", text},          {"word_classes", classes}, {"gestures", phrases}};
  if (synonyms) clip.provenance["words"] = "synonyms";
  return result;
}

void write_synthetic_corpus(const CorpusOptions& options) {
  if (options.clips < 1) throw InputError("--clips", "", "must be at least 1");
  if (options.speakers < 1) throw InputError("--speakers", "", "must be at least 1");
  std::filesystem::create_directories(options.out);
  std::vector<SpeakerStyle> speakers;
  nlohmann::json speaker_list = nlohmann::json::array();
  for (int k = 0; k < options.speakers; ++k) {
    speakers.push_back(make_speaker(options.seed, k));
    speaker_list.push_back(speakers.back().to_json());
  }
  nlohmann::json clip_list = nlohmann::json::array();
  for (int i = 0; i < options.clips; ++i) {
    const SpeakerStyle& speaker = speakers[i % options.speakers];
    const SyntheticClip clip = synthesise_clip(options.seed, i, speaker, options.synonyms);
    write_wav(options.out / (clip.name + ".wav"), clip.audio);
    write_transcript_json(options.out / (clip.name + ".json"), clip.transcript);
    write_clip(options.out / (clip.name + ".clip.json"), clip.clip);
    clip_list.push_back({{"name", clip.name}, {"speaker", speaker.id}});
    if (options.progress) options.progress(i + 1, options.clips);
  }
  const nlohmann::json corpus = {{"format", kSyntheticCorpusFormat}, {"version", 1},
                                 {"seed", options.seed},             {"words", options.synonyms ? "synonyms" : "original"},
                                 {"clips", clip_list},
                                 {"speakers", speaker_list}};
  write_text_atomically(options.out / "corpus.json", corpus.dump(1) + "\n");
}

}  // namespace gesturegen
