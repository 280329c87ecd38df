// gesturegen transcribe: word timings from the audio itself — a script aligned to the speech
// (--text), or the words recognised when there is none.
#include <fmt/core.h>

#include "core/audio/audio_io.h"
#include "core/cli/commands.h"
#include "core/cli/speech_step.h"
#include "core/speech/transcription.h"
#include "core/text/textgrid_writer.h"
#include "core/text/transcript_io.h"

namespace gesturegen::cli {

void add_transcribe_command(CLI::App& app) {
  struct Options {
    std::string audio, text, out, textgrid;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "transcribe",
      "Word timings from speech audio (US English, CMU PocketSphinx): with --text the script's words are\n"
      "aligned to the audio in one pass (silences and fillers between words allowed; words missing from\n"
      "the dictionary pronounced by espeak-ng's rules) and checked against the sound (speech left to silence,\n"
      "words that fit far worse than elsewhere), so a script that does not belong to the audio is reported\n"
      "(exit 2) instead of forced onto it; without\n"
      "--text the words are recognised. Writes the transcript JSON [{\"word\", \"start\", \"end\"}] (seconds).");
  sub->add_option("--audio", options->audio, "Speech audio (WAV, FLAC, OGG; any rate, any channels)")->required();
  sub->add_option("--text", options->text,
                  "The script: a plain-text file of the words said (a JSON or TextGrid transcript's words are "
                  "used too, their times ignored)");
  sub->add_option("--out", options->out, "Timed transcript to write (.json)")->required();
  sub->add_option("--textgrid", options->textgrid, "Also write the words as a Praat TextGrid (tier \"words\")");
  sub->callback([options] {
    std::optional<std::vector<std::string>> script;
    if (!options->text.empty()) {
      const TranscriptFile file = read_transcript(options->text);
      if (file.has_times()) fmt::print("transcribe: {} has times; only its words are used\n", options->text);
      script.emplace();
      for (const TimedWord& w : file.words) script->push_back(w.word);
    }
    const MonoAudio audio = load_audio(options->audio);
    const Transcription t =
        transcribe_speech(audio.samples, script, options->text.empty() ? "script" : options->text,
                          print_speech_progress("transcribe"));
    write_transcript_json(options->out, t.words);
    if (!options->textgrid.empty()) write_textgrid(options->textgrid, t.words, audio.duration_s());
    for (const std::string& line : t.summary()) fmt::print("transcribe: {}\n", line);
    fmt::print("transcribe: {} words → {}{}\n", t.words.size(), options->out,
               options->textgrid.empty() ? "" : " and " + options->textgrid);
  });
}

}  // namespace gesturegen::cli
