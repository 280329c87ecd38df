#include "core/runtime/minilm_file.h"

#include "core/common/input_error.h"
#include "core/runtime/model_weights.h"

namespace gesturegen::runtime {

MiniLmFile load_minilm_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(source, "", "MiniLM weights file does not exist");
  const ModelWeights weights = ModelWeights::read(path);
  std::map<std::string, std::vector<int64_t>> shapes;
  for (const std::string& name : weights.names()) shapes[name] = weights.shape_of(name);
  MiniLmFileMetadata header = read_minilm_header(weights.metadata(), shapes, source);
  auto encoder = std::make_shared<const MiniLmEncoder>(header.config, weights);
  return {std::move(header), std::move(encoder), path};
}

std::shared_ptr<MiniLmTextFeaturiser> make_minilm_featuriser(const MiniLmFile& file) {
  return std::make_shared<MiniLmTextFeaturiser>(file.encoder, file.tokenizer);
}

}  // namespace gesturegen::runtime
