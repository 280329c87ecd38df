// gesturegen corpus synth: the built-in synthetic speech–gesture corpus.
#include <chrono>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/data/synthetic_corpus.h"

namespace gesturegen::cli {

void add_corpus_command(CLI::App& app) {
  CLI::App* corpus = app.add_subcommand("corpus", "Build the synthetic speech-gesture corpus");
  corpus->require_subcommand(1);
  auto options = std::make_shared<CorpusOptions>();
  auto out = std::make_shared<std::string>();
  CLI::App* synth = corpus->add_subcommand(
      "synth",
      "Write N clips (NAME.wav, NAME.json transcript, NAME.clip.json gestures) spoken by the "
      "built-in voice, with gestures made from the words and the speech energy "
      "(docs/synthetic_corpus.md). The same seed gives byte-identical files.");
  synth->add_option("--out", *out, "Output folder")->required();
  synth->add_option("--clips", options->clips, "Number of clips (default 100)");
  synth->add_option("--seed", options->seed, "Random seed (default 1)");
  synth->add_option("--speakers", options->speakers, "Number of speakers, each with its own voice and style (default 4)");
  synth->add_flag("--synonyms", options->synonyms,
                  "Replace every gesture-carrying word by a synonym the corpus never uses (\"gigantic\" for "
                  "\"big\"): the same sentences and gestures as without it, a held-out test of what a text "
                  "featuriser generalises (docs/synthetic_corpus.md)");
  synth->callback([options, out] {
    options->out = *out;
    const auto start = std::chrono::steady_clock::now();
    options->progress = [](int done, int total) {
      fmt::print(stderr, "\rcorpus: {}/{} clips", done, total);
      if (done == total) fmt::print(stderr, "\n");
    };
    write_synthetic_corpus(*options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print(stderr, "corpus: {} clips, {} speakers in {} ({:.1f} s)\n", options->clips, options->speakers, *out, seconds);
  });
}

}  // namespace gesturegen::cli
