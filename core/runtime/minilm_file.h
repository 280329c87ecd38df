#pragma once
// The MiniLM text-encoder file (core/model_files/minilm_file.h describes it) read for the
// runtime: the same checks of its metadata and tensors as the libtorch loader
// (core/model_files/minilm_file_metadata.h), then the tensors as float32 arrays (float16 files
// widened) into the runtime's encoder. No libtorch.
#include <filesystem>
#include <memory>

#include "core/model_files/minilm_file_metadata.h"
#include "core/runtime/minilm_encoder.h"
#include "core/runtime/minilm_text_featuriser.h"

namespace gesturegen::runtime {

struct MiniLmFile : MiniLmFileMetadata {
  std::shared_ptr<const MiniLmEncoder> encoder;  // shared with the featurisers made from it
  std::filesystem::path path;
};

// Throws InputError naming the file and the field for another format or version, missing
// metadata, a tensor that is missing, unexpected or of the wrong shape, or a bad vocabulary.
MiniLmFile load_minilm_file(const std::filesystem::path& path);

// The featuriser over a loaded file.
std::shared_ptr<MiniLmTextFeaturiser> make_minilm_featuriser(const MiniLmFile& file);

}  // namespace gesturegen::runtime
