#pragma once
// The built-in synthetic speech–gesture corpus (`gesturegen corpus synth`). For each clip:
//   NAME.wav        16 kHz mono speech of 2–4 generated sentences by the speaker's voice,
//                   with 0.3 s of silence before and after
//   NAME.json       its transcript (word timings from the voice), seconds
//   NAME.clip.json  ted10 dir-vecs at 15 fps in the dataset frame, ⌊duration · 15⌋ frames,
//                   audio and transcript referenced, provenance listing the gesture phrases
// and corpus.json: {"format": "gesturegen-synthetic-corpus", "version": 1, "seed",
// "words": "original" | "synonyms", "clips": [{"name", "speaker"}], "speakers": [style…]}. Deterministic: the same seed, clip count and
// speaker count give byte-identical files (clip i depends only on seed, i and its speaker).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "core/audio/audio_io.h"
#include "core/data/clip.h"
#include "core/data/synthetic_gestures.h"

namespace gesturegen {

constexpr const char* kSyntheticCorpusFormat = "gesturegen-synthetic-corpus";

struct SyntheticClip {
  std::string name;
  MonoAudio audio;
  Transcript transcript;
  Clip clip;
};

// Clip `index` of a corpus with `seed`, spoken by `speaker`. With `synonyms`, every gesturing
// word is replaced by its synonym (synthetic_sentences.h) before the voice speaks it: the same
// sentences, word classes and gesture rules as the corpus of that seed without synonyms, in
// words the original corpus never uses — a held-out test of what a text featuriser generalises.
SyntheticClip synthesise_clip(uint64_t seed, int index, const SpeakerStyle& speaker, bool synonyms = false);

struct CorpusOptions {
  std::filesystem::path out;
  int clips = 100;
  uint64_t seed = 1;
  int speakers = 4;
  // Called after each clip with (clips done, clips total).
  std::function<void(int, int)> progress;
  bool synonyms = false;  // gesturing words replaced by synonyms the corpus never uses
};

// Writes the corpus into `out` (created if needed). Throws InputError for clips < 1 or
// speakers < 1.
void write_synthetic_corpus(const CorpusOptions& options);

}  // namespace gesturegen
