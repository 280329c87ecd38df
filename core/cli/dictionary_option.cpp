#include "core/cli/dictionary_option.h"

#include <fmt/core.h>

#include "core/gesture_dictionary/dictionary_playback.h"

namespace gesturegen::cli {

CLI::Option* add_dictionary_option(CLI::App* command, std::string& path) {
  return command->add_option("--dictionary", path,
                             "Gesture dictionary (.dict.json from gesturegen dictionary add): its entries play where\n"
                             "their phrases, or similar ones, are spoken (docs/dictionary.md)");
}

std::shared_ptr<const GestureDictionary> read_dictionary_option(const std::string& path) {
  if (path.empty()) return nullptr;
  return std::make_shared<const GestureDictionary>(read_gesture_dictionary(path));
}

void print_dictionary_report(const Clip& clip, const std::string& command) {
  if (!clip.provenance.contains("gesture_dictionary")) return;
  for (const std::string& line : dictionary_report_lines(clip.provenance["gesture_dictionary"]))
    fmt::print(stderr, "{}: dictionary: {}\n", command, line);
}

}  // namespace gesturegen::cli
