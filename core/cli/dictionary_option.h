#pragma once
// --dictionary of generate and demo: one option, one reading, one report.
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "core/data/clip.h"
#include "core/gesture_dictionary/gesture_dictionary.h"

namespace gesturegen::cli {

CLI::Option* add_dictionary_option(CLI::App* command, std::string& path);

// The dictionary file read and checked (InputError naming the file and the field), or null
// when `path` is empty. Called before anything is written.
std::shared_ptr<const GestureDictionary> read_dictionary_option(const std::string& path);

// The clip's "gesture_dictionary" provenance as lines on stderr, "<command>: dictionary: …".
void print_dictionary_report(const Clip& clip, const std::string& command);

}  // namespace gesturegen::cli
