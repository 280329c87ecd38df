// bench dictionary: in-process generation of 60 s of speech with a timed transcript by the
// end-to-end model, warm, with a gesture dictionary of 100 entries whose phrases are words of that
// speech (each entry 24 frames of motion) against the same generation without one, timed in
// alternation (paired_seconds_per_call): once as the entries come (similar phrases looked for:
// every spoken and entry word's MiniLM feature alone, which the model's per-frame word features
// have already put in the process's cache, core/text/word_alone_features.h) and once with every
// threshold 1 (said phrases only: no features). `ratio` is with / without, the median of the
// rounds' ratios.
#include <set>

#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/bench/speech_words.h"
#include "core/generate/clip_generation.h"
#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/skeleton/ted10.h"

namespace gesturegen {

namespace {

constexpr int kEntries = 100;
constexpr int kEntryFrames = 24;

// kEntries entries, one per distinct word of the transcript (the first kEntries of them), each
// the mean pose with the right forearm swinging, stroke at frame 8.
std::shared_ptr<const GestureDictionary> dictionary_of(const Transcript& words) {
  auto dictionary = std::make_shared<GestureDictionary>();
  std::set<std::string> seen;
  for (const TimedWord& word : words) {
    if (int(dictionary->entries.size()) == kEntries) break;
    if (!seen.insert(word.word).second) continue;
    DictionaryEntry entry;
    entry.phrase = word.word;
    entry.stroke = 8;
    entry.dir_vecs.resize(kEntryFrames, ted10::kPoseDims);
    for (int f = 0; f < kEntryFrames; ++f) {
      for (int b = 0; b < ted10::kBoneCount; ++b) bone_vector(entry.dir_vecs, f, b) = ted10::mean_dir_vec()[size_t(b)];
      const float swing = 0.5f * std::sin(0.4f * float(f + int(seen.size())));
      bone_vector(entry.dir_vecs, f, ted10::kRightForearm) =
          (ted10::mean_dir_vec()[ted10::kRightForearm] + Eigen::Vector3f(0, -swing, swing)).normalized();
    }
    dictionary->entries.push_back(std::move(entry));
  }
  return dictionary;
}

}  // namespace

nlohmann::json bench_dictionary(const BenchOptions& options) {
  constexpr double kSpeechSeconds = 60.0;
  const std::filesystem::path model_path = options.model.empty() ? default_model_path() : options.model;
  const std::shared_ptr<GenerationModel> model = open_generation_model(model_path, "cpu");
  Speech speech;
  speech.audio = speech_like_signal(kSpeechSeconds);
  speech.words = speech_transcript(kSpeechSeconds, 17);
  const std::shared_ptr<const GestureDictionary> entries = dictionary_of(speech.words);
  auto said_only = std::make_shared<GestureDictionary>(*entries);
  for (DictionaryEntry& entry : said_only->entries) entry.threshold = 1.f;
  auto time_with = [&](std::shared_ptr<const GestureDictionary> dictionary, const std::string& what) {
    GenerationSettings with;
    with.dictionary = std::move(dictionary);
    Clip played;
    const PairedSeconds timing = paired_seconds_per_call([&] { played = generate_clip(*model, speech, with); },
                                                         [&] { generate_clip(*model, speech); }, options.min_seconds);
    const auto& report = played.provenance["gesture_dictionary"];
    say(options, "dictionary (" + what + "): 60 s of speech with " + std::to_string(kEntries) + " entries " +
                     std::to_string(timing.a_s) + " s, without " + std::to_string(timing.b_s) + " s (" +
                     std::to_string(timing.ratio) + "×; " + std::to_string(report["played"].size()) + " played)");
    return nlohmann::json{{"with_s", timing.a_s},           {"without_s", timing.b_s},
                          {"ratio", timing.ratio},          {"rounds", timing.rounds},
                          {"played", report["played"].size()}, {"similar_phrases", report["similar_phrases"]}};
  };
  nlohmann::json report = time_with(entries, "similar phrases too");
  report["said_only"] = time_with(said_only, "said phrases only");
  report["speech_s"] = kSpeechSeconds;
  report["entries"] = kEntries;
  report["model"] = model_path.string();
  return {{"dictionary", report}};
}

}  // namespace gesturegen
