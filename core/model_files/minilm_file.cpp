#include "core/model_files/minilm_file.h"

#include <stdexcept>

#include "core/common/input_error.h"
#include "core/model_files/safetensors.h"

namespace gesturegen {

MiniLmFile load_minilm_file(const std::filesystem::path& path) {
  const std::string source = path.string();
  if (!std::filesystem::is_regular_file(path)) throw InputError(source, "", "MiniLM weights file does not exist");
  const SafetensorsFile file = read_safetensors(path);
  std::map<std::string, std::vector<int64_t>> shapes;
  for (const auto& [name, tensor] : file.tensors) shapes[name] = tensor.sizes().vec();
  MiniLmFileMetadata header = read_minilm_header(file.metadata, shapes, source);
  MiniLmEncoder encoder(header.config);
  torch::NoGradGuard no_grad;
  for (auto& item : encoder->named_parameters()) {
    const std::string& name = item.key();
    const auto it = file.tensors.find(name);
    // read_minilm_header checked the file against minilm_tensor_shapes; the module names the same.
    if (it == file.tensors.end()) throw std::logic_error("MiniLmEncoder has a parameter minilm_tensor_shapes lacks: " + name);
    const torch::Tensor& stored = it->second;
    if (stored.scalar_type() != torch::kFloat32 && stored.scalar_type() != torch::kFloat16)
      throw InputError(source, "header." + name + ".dtype", "must be F32 or F16");
    item.value().copy_(stored.to(torch::kFloat32));
  }
  encoder->eval();
  return {std::move(header), encoder, path};
}

std::shared_ptr<MiniLmTextFeaturiser> make_minilm_featuriser(const MiniLmFile& file) {
  return std::make_shared<MiniLmTextFeaturiser>(file.encoder, file.tokenizer);
}

}  // namespace gesturegen
