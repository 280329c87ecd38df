#include "core/speech/speech_model.h"

#include <cstdlib>

#include "core/common/input_error.h"

namespace gesturegen {

SpeechModel default_speech_model() {
  std::filesystem::path folder = std::filesystem::path(GESTUREGEN_POCKETSPHINX_MODEL_DIR) / "en-us";
  const char* env = std::getenv("GESTUREGEN_SPEECH_MODEL");
  const bool from_env = env && *env;
  if (from_env) folder = env;
  SpeechModel model{folder / "en-us", folder / "cmudict-en-us.dict", folder / "en-us.lm.bin"};
  const std::string remedy = from_env ? " ($GESTUREGEN_SPEECH_MODEL names this folder)"
                                      : " (install Debian's pocketsphinx-en-us: scripts/setup.sh does)";
  for (const std::filesystem::path& needed : {model.acoustic_model / "mdef", model.dictionary, model.language_model})
    if (!std::filesystem::is_regular_file(needed))
      throw InputError(needed.string(), "", "the speech model file is missing" + remedy);
  return model;
}

}  // namespace gesturegen
