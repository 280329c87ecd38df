#pragma once
// Starting a part of the network from pretrained weights (DESIGN §5: the AST backbone "can start
// from a pretrained AST when the user has one"), e.g.
//   gesturegen train --config ast-static.json --init-audio-encoder pretrained.safetensors …
// The file is safetensors, not TorchScript: like our checkpoints it is pure data, so loading it
// runs no code. Its tensors may be named as in a gesturegen checkpoint
// ("generator.audio_encoder.<name>", so any trained model.safetensors with the same backbone
// sizes works) or bare ("<name>", an export of just the encoder). Every parameter and buffer of
// the part must be found with its exact shape; anything else in the file is ignored. An encoder
// of other sizes (a 12-layer, 768-wide AudioSet AST) cannot be poured into ours: the error names
// the first tensor that does not fit.
#include <filesystem>
#include <string>

#include <torch/torch.h>

namespace gesturegen {

// Copies the tensors into `part` (in place, no gradient). `prefix` is the part's name inside a
// checkpoint ("generator.audio_encoder."). Returns how many tensors were copied.
int64_t load_pretrained_part(torch::nn::Module& part, const std::string& prefix, const std::filesystem::path& file);

}  // namespace gesturegen
