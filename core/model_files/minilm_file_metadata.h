#pragma once
// What a MiniLM text-encoder file (minilm_file.h describes it) says besides its weights, read
// and checked without libtorch: the format and version, the model's config, its WordPiece
// tokenizer (vocab, tokenizer_config, max_seq_length), and which tensors, in which shapes, the
// encoder reads. The libtorch loader (minilm_file.h) and the runtime's
// (core/runtime/minilm_file.h) both read a file through this one check, so a file one of them
// refuses the other refuses too, with the same message.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/model/minilm_config.h"
#include "core/text/wordpiece_tokenizer.h"

namespace gesturegen {

constexpr const char* kTextEncoderFormat = "gesturegen-text-encoder";

struct MiniLmFileMetadata {
  MiniLmConfig config;
  std::shared_ptr<const WordPieceTokenizer> tokenizer;
  std::string model, licence, source, dtype;  // source: where the converter took the weights from
};

// A file's safetensors header: its __metadata__ strings and each tensor's shape by name. Throws
// InputError(source, "__metadata__.<key>" or "header.<tensor>…", …) for another format or
// version, a key missing or unknown, pooling other than mean with L2 normalisation, a bad config
// or vocabulary, a vocabulary that is not config.vocab_size long, sentences longer than the
// model's positions, embeddings that are not the 384-d text features gesturegen reads
// (kTextFeatureDims), and a tensor of minilm_tensor_shapes(config) missing or of another shape,
// or one the encoder does not read.
MiniLmFileMetadata read_minilm_header(const std::map<std::string, std::string>& metadata,
                                      const std::map<std::string, std::vector<int64_t>>& tensor_shapes,
                                      const std::string& source);

// The tensors a MiniLM encoder of `config` reads, under their Hugging Face names
// (embeddings.word_embeddings.weight, encoder.layer.0.attention.self.query.bias, …), with their
// shapes as torch stores them (a Linear's weight out × in).
std::map<std::string, std::vector<int64_t>> minilm_tensor_shapes(const MiniLmConfig& config);

}  // namespace gesturegen
