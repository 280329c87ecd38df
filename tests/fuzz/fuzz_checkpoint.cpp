// safetensors checkpoints: the header (dtypes, shapes, offsets against the file's size) and the
// gesturegen metadata checked before a network is built (format, version, normalisation, the
// model config).
#include "core/model_files/checkpoint_metadata.h"
#include "core/model_files/safetensors_layout.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gesturegen::fuzz::read_or_refuse([&] {
    const auto layout = gesturegen::parse_safetensors_layout(gesturegen::fuzz::as_text(data, size), "fuzz.safetensors");
    for (const auto& tensor : layout.tensors)
      if (tensor.end > size - layout.data_offset) __builtin_trap();  // the layout promised these bytes exist
    gesturegen::check_checkpoint_metadata(layout.metadata, "fuzz.safetensors");
    for (const char* key : {"provenance", "training_state"})
      if (layout.metadata.count(key)) gesturegen::checkpoint_metadata_json(layout.metadata, "fuzz.safetensors", key);
  });
  return 0;
}
