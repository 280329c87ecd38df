#include "core/runtime/segment_generation.h"

#include "core/runtime/retrieved_motion.h"

namespace gesturegen::runtime {

Sequences generate_segments(const RuntimeModel& model, const SegmentBatch& batch) {
  if (const BaselineNetwork* baseline = model.baseline()) return baseline->poses(batch);
  Matrix values;
  Sequences retrieved = batch.gesture_track;
  if (const DictionaryMemory* dictionary = model.dictionary()) {
    MemoryRead read = dictionary->read(batch.text_feature);
    values = std::move(read.values);
    if (const PoseAutoencoderDecoder* decoder = model.pose_decoder())
      retrieved = aligned_retrieved_motion(decoder->decode(values), batch.word_tokens, read.words);
  }
  const PoseGeneratorRuntime& generator = *model.generator();
  const Sequences unseeded =
      generator.unseeded_input(generator.encode_audio(batch.log_mel), values, retrieved, batch.word_features);
  return generator.decode_input(unseeded, generator.seed_features(batch.seed, batch.seed_mask));
}

}  // namespace gesturegen::runtime
