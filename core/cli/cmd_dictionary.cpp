// gesturegen dictionary: the user's gesture dictionary (docs/dictionary.md): add an entry from a
// BVH or a clip, list the entries, show one, remove one. Every change rewrites the file atomically.
#include <filesystem>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/common/input_error.h"
#include "core/gesture_dictionary/entry_motion.h"
#include "core/gesture_dictionary/gesture_dictionary.h"

namespace gesturegen::cli {

namespace {

namespace fs = std::filesystem;

size_t entry_index(const GestureDictionary& dictionary, int index, const std::string& path) {
  if (index < 0 || size_t(index) >= dictionary.entries.size())
    throw InputError(path, "entries[" + std::to_string(index) + "]",
                     "does not exist: the dictionary has " + std::to_string(dictionary.entries.size()) +
                         " entries (numbered from 0, as list prints them)");
  return size_t(index);
}

std::string summary(const DictionaryEntry& entry) {
  return fmt::format("\"{}\": {} frames ({:.2f} s), stroke at {}, {} arm{}, strength {:g}, offset {}, threshold {:g}{}",
                     entry.phrase, entry.frame_count(), entry.frame_count() / kDictionaryFps, entry.stroke,
                     hand_name(entry.hand), entry.hand == GestureHand::Both ? "s" : "", entry.strength, entry.offset,
                     entry.similarity_threshold(), entry.enabled ? "" : ", disabled");
}

void add_add(CLI::App& parent) {
  struct Options {
    std::string phrase, motion, frames, bone_map, hand = "both", out;
    std::optional<int> stroke, offset;
    std::optional<float> strength, threshold;
    bool disabled = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = parent.add_subcommand(
      "add", "Add an entry: a phrase and the motion to play when it is spoken (written to --out, created if absent)");
  sub->add_option("--phrase", options->phrase, "The words that trigger it (one or more; case and punctuation ignored)")->required();
  sub->add_option("--motion", options->motion, "A BVH file, or a ted10 clip (.clip.json, 15 fps)")->required();
  sub->add_option("--frames", options->frames, "FIRST:END, frames of the motion as given (the BVH's rate, the clip's 15 fps), END exclusive (default: all)");
  sub->add_option("--stroke", options->stroke, "The frame of the motion (same count as --frames) that lands on the phrase's first word onset\n(default: where the arms are farthest from the range's first frame)");
  sub->add_option("--bonemap", options->bone_map, "Bone map JSON for a BVH whose joint names are not detected");
  sub->add_option("--hand", options->hand, "Arms it drives: both (default), left, right, or either (its own arm, or mirrored onto the other)");
  sub->add_option("--strength", options->strength, "0 to 1: how closely the arms follow it (default 1: exactly)");
  sub->add_option("--offset", options->offset, "Frames at 15 fps the stroke lands after the onset (negative: before; default 0)");
  sub->add_option("--threshold", options->threshold, fmt::format("Cosine above which a similar phrase plays it (default {:g})", kDefaultSimilarityThreshold));
  sub->add_flag("--disabled", options->disabled, "Add it switched off");
  sub->add_option("--out", options->out, "Dictionary file (.dict.json) to add to")->required();
  sub->callback([options] {
    EntryMotionRequest request;
    if (!options->frames.empty()) request.frames = parse_frame_range(options->frames);
    request.stroke = options->stroke;
    if (!options->bone_map.empty()) {
      request.bone_map = read_bone_map(options->bone_map);
      request.bone_map_source = options->bone_map;
    }
    // The dictionary is read before the motion is converted: a bad file fails first, and nothing
    // is written unless everything worked.
    GestureDictionary dictionary;
    if (fs::exists(options->out)) dictionary = read_gesture_dictionary(options->out);
    EntryMotion motion = entry_motion_from_file(options->motion, request);
    DictionaryEntry entry;
    entry.phrase = options->phrase;
    entry.dir_vecs = std::move(motion.dir_vecs);
    entry.stroke = motion.stroke;
    entry.hand = parse_hand_name(options->hand, "--hand");
    if (options->strength) entry.strength = *options->strength;
    if (options->offset) entry.offset = *options->offset;
    entry.threshold = options->threshold;
    entry.enabled = !options->disabled;
    entry.source = std::move(motion.source);
    check_entry(entry, "the new entry", "");
    dictionary.entries.push_back(std::move(entry));
    write_gesture_dictionary(options->out, dictionary);
    fmt::print("{}: entry {} {}\n", options->out, dictionary.entries.size() - 1, summary(dictionary.entries.back()));
  });
}

void add_list(CLI::App& parent) {
  auto path = std::make_shared<std::string>();
  CLI::App* sub = parent.add_subcommand("list", "List the entries, numbered from 0");
  sub->add_option("dictionary", *path, "Dictionary file (.dict.json)")->required();
  sub->callback([path] {
    const GestureDictionary dictionary = read_gesture_dictionary(*path);
    if (dictionary.entries.empty()) fmt::print("{}: no entries\n", *path);
    for (size_t i = 0; i < dictionary.entries.size(); ++i) fmt::print("{:3}  {}\n", i, summary(dictionary.entries[i]));
  });
}

void add_show(CLI::App& parent) {
  struct Options {
    std::string path;
    int index = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = parent.add_subcommand("show", "Show one entry: its settings and where its motion came from");
  sub->add_option("dictionary", options->path, "Dictionary file (.dict.json)")->required();
  sub->add_option("entry", options->index, "Its number, as list prints it")->required();
  sub->callback([options] {
    const GestureDictionary dictionary = read_gesture_dictionary(options->path);
    const DictionaryEntry& entry = dictionary.entries[entry_index(dictionary, options->index, options->path)];
    fmt::print("entry {} {}\n", options->index, summary(entry));
    if (entry.hand == GestureHand::Either)
      fmt::print("  its motion's own arm: {}\n", hand_name(active_hand(entry.dir_vecs)));
    fmt::print("  source: {}\n", entry.source.dump());
  });
}

void add_remove(CLI::App& parent) {
  struct Options {
    std::string path;
    int index = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = parent.add_subcommand("remove", "Remove one entry (the file is rewritten; later entries move up by one)");
  sub->add_option("dictionary", options->path, "Dictionary file (.dict.json)")->required();
  sub->add_option("entry", options->index, "Its number, as list prints it")->required();
  sub->callback([options] {
    GestureDictionary dictionary = read_gesture_dictionary(options->path);
    const size_t index = entry_index(dictionary, options->index, options->path);
    const std::string removed = summary(dictionary.entries[index]);
    dictionary.entries.erase(dictionary.entries.begin() + long(index));
    write_gesture_dictionary(options->path, dictionary);
    fmt::print("{}: removed entry {} {}; {} left\n", options->path, index, removed, dictionary.entries.size());
  });
}

}  // namespace

void add_dictionary_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "dictionary",
      "Your gestures for your words: a gesture dictionary file (.dict.json) whose entries play when their\n"
      "phrases are spoken (generate --dictionary, demo --dictionary; docs/dictionary.md)");
  sub->require_subcommand(1);
  add_add(*sub);
  add_list(*sub);
  add_show(*sub);
  add_remove(*sub);
}

}  // namespace gesturegen::cli
