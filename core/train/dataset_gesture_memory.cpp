#include "core/train/dataset_gesture_memory.h"

#include <cstring>
#include <map>
#include <stdexcept>

#include "core/gesture_memory/gesture_track.h"
#include "core/gesture_memory/gesture_window.h"
#include "core/text/frame_alignment.h"

namespace gesturegen {

namespace {

constexpr Split kSplits[] = {Split::Train, Split::Val, Split::Test};

// The frame of `clip` frames [first, first + rows) as one sequence, from whichever segment holds each.
PoseSequence clip_frames(const std::vector<SegmentView>& segments, int frames) {
  PoseSequence poses = PoseSequence::Zero(frames, ted10::kPoseDims);
  for (const SegmentView& s : segments)
    for (int f = 0; f < kSegmentFrames && s.first_frame + f < frames; ++f)
      poses.row(s.first_frame + f) = Eigen::Map<const PoseFrame>(s.poses + f * ted10::kPoseDims);
  return poses;
}

// Where the window of a word with `onset` lies inside one segment: a pointer to its first frame,
// or null when no segment holds the whole window (the clip's first and last words).
const float* window_in_segments(const std::vector<SegmentView>& segments, int onset) {
  const int start = onset - kGestureLeadFrames, end = onset + kGestureFollowFrames;
  for (const SegmentView& s : segments)
    if (s.first_frame <= start && end <= s.first_frame + kSegmentFrames)
      return s.poses + (start - s.first_frame) * ted10::kPoseDims;
  return nullptr;
}

}  // namespace

DatasetGestureMemory::DatasetGestureMemory(const Dataset& data, const TextFeaturiser& featuriser) : data_(data) {
  clips_.resize(data.clip_names().size());
  std::vector<Split> clip_split(clips_.size(), Split::Train);
  std::vector<std::vector<std::string>> frame_words(clips_.size());
  const auto& vocabulary = data.vocabulary();
  for (const Split split : kSplits)
    for (int64_t i = 0; i < data.size(split); ++i) {
      const SegmentView view = data.segment(split, i);
      if (view.clip < 0 || size_t(view.clip) >= clips_.size()) continue;
      clips_[size_t(view.clip)].segments.push_back(view);
      clip_split[size_t(view.clip)] = split;
      auto& words = frame_words[size_t(view.clip)];
      if (int(words.size()) < view.first_frame + kSegmentFrames) words.resize(size_t(view.first_frame + kSegmentFrames), kPadToken);
      for (int f = 0; f < kSegmentFrames; ++f) {
        const int32_t id = view.word_ids[f];
        words[size_t(view.first_frame + f)] = id > 0 && size_t(id) < vocabulary.size() ? vocabulary[size_t(id)] : kPadToken;
      }
    }
  clip_split_ = clip_split;
  std::vector<std::vector<std::string>> phrases;
  int64_t word_count = 0;
  for (size_t c = 0; c < clips_.size(); ++c) {
    ClipWords& clip = clips_[c];
    clip.words = spoken_words(frame_words[c]);
    clip.first_word = word_count;
    word_count += int64_t(clip.words.size());
    for (const WordRange& range : context_phrases(clip.words)) {
      std::vector<std::string>& phrase = phrases.emplace_back();
      for (size_t w = range.begin; w < range.end; ++w) phrase.push_back(clip.words[w].word);
    }
  }
  const std::vector<TextFeature> features = featuriser.words_in_context(phrases);
  if (int64_t(features.size()) != word_count)
    throw std::logic_error("DatasetGestureMemory: the featuriser gave " + std::to_string(features.size()) +
                           " word features for " + std::to_string(word_count) + " words");
  keys_.resize(size_t(word_count) * kTextFeatureDims);
  for (size_t w = 0; w < features.size(); ++w)
    std::copy(features[w].begin(), features[w].end(), keys_.begin() + long(w * kTextFeatureDims));
}

int64_t DatasetGestureMemory::use_training_entries(int top_k) {
  entry_motion_.clear(), entry_weight_.clear(), entry_clip_.clear(), entry_word_id_.clear(), entry_onset_.clear();
  entry_keys_.clear(), entry_words_.clear(), entry_word_index_.clear();
  std::map<std::string, int32_t> word_ids;
  for (size_t c = 0; c < clips_.size(); ++c) {
    const ClipWords& clip = clips_[c];
    if (clip_split_[c] != Split::Train || clip.words.empty()) continue;
    int frames = 0;
    for (const SegmentView& s : clip.segments) frames = std::max(frames, s.first_frame + kSegmentFrames);
    const PoseFrame rest = clip_rest_pose(clip_frames(clip.segments, frames));
    for (size_t w = 0; w < clip.words.size(); ++w) {
      const float* window = window_in_segments(clip.segments, clip.words[w].onset);
      if (!window) continue;
      entry_motion_.push_back(window);
      entry_weight_.push_back(float(window_departure_deg(window, rest)));  // degrees until the candidates are known
      entry_word_index_.push_back(clip.first_word + int64_t(w));
      entry_clip_.push_back(int32_t(c));
      const auto [at, added] = word_ids.emplace(clip.words[w].word, int32_t(entry_words_.size()));
      if (added) entry_words_.push_back(clip.words[w].word);
      entry_word_id_.push_back(at->second);
      entry_onset_.push_back(clip.words[w].onset);
      const float* key = keys_.data() + (clip.first_word + int64_t(w)) * kTextFeatureDims;
      entry_keys_.insert(entry_keys_.end(), key, key + kTextFeatureDims);
    }
  }
  std::vector<int32_t> own_clip;
  for (size_t c = 0; c < clips_.size(); ++c) own_clip.insert(own_clip.end(), clips_[c].words.size(), int32_t(c));
  const GestureKeys memory{entry_keys_.data(), entry_clip_.data(), entry_count()};
  candidates_ = nearest_entries(memory, keys_.data(), int64_t(own_clip.size()), own_clip, top_k);
  // The weights (gesture_window.h): departure from rest times consistency with the entries the
  // entry's own word retrieves.
  for (int64_t e = 0; e < entry_count(); ++e) {
    const auto& others = candidates_[size_t(entry_word_index_[size_t(e)])];
    double distance = 0;
    for (const RetrievedEntry& other : others) distance += window_distance_deg(motion_of(e), motion_of(other.entry));
    if (!others.empty()) distance /= double(others.size());
    entry_weight_[size_t(e)] = gesture_weight(entry_weight_[size_t(e)], distance);
  }
  return entry_count();
}

void DatasetGestureMemory::use_model_entries(const GestureMemoryStore& store, int top_k) {
  model_tables_ = tables_of(store);
  const int64_t n = store->entries();
  entry_motion_.resize(size_t(n));
  entry_weight_.assign(model_tables_.weight.data_ptr<float>(), model_tables_.weight.data_ptr<float>() + n);
  for (int64_t e = 0; e < n; ++e) entry_motion_[size_t(e)] = model_tables_.motion_of(e);
  entry_clip_.assign(model_tables_.clip.data_ptr<int32_t>(), model_tables_.clip.data_ptr<int32_t>() + n);
  entry_word_id_.assign(model_tables_.word.data_ptr<int32_t>(), model_tables_.word.data_ptr<int32_t>() + n);
  entry_onset_.assign(model_tables_.onset.data_ptr<int32_t>(), model_tables_.onset.data_ptr<int32_t>() + n);
  candidates_ = nearest_entries(model_tables_.key_view(), keys_.data(), int64_t(keys_.size() / kTextFeatureDims), {}, top_k);
}

void DatasetGestureMemory::record_names(GestureMemoryConfig& config) const {
  config.words = entry_words_;
  config.clips = data_.clip_names();
}

void DatasetGestureMemory::store_into(GestureMemoryStore& store) const {
  const int64_t n = entry_count();
  if (store->entries() != n)
    throw std::invalid_argument("DatasetGestureMemory::store_into: the store holds " + std::to_string(store->entries()) +
                                " entries, the dataset gives " + std::to_string(n));
  torch::Tensor keys = torch::from_blob(const_cast<float*>(entry_keys_.data()), {n, kTextFeatureDims}).clone();
  torch::Tensor motion = torch::empty({n, kGestureWindowFrames, ted10::kPoseDims});
  for (int64_t e = 0; e < n; ++e)
    std::memcpy(motion[e].data_ptr<float>(), entry_motion_[size_t(e)], sizeof(float) * kGestureWindowFrames * ted10::kPoseDims);
  auto ints = [](const std::vector<int32_t>& v) { return torch::tensor(v, torch::kInt32); };
  store->set(keys.to(torch::kFloat16), motion.to(torch::kFloat16), torch::tensor(entry_weight_), ints(entry_clip_),
             ints(entry_word_id_), ints(entry_onset_));
}

torch::Tensor DatasetGestureMemory::tracks(Split split, const std::vector<int64_t>& indices,
                                           const GestureMemoryConfig* config) const {
  const int64_t b = int64_t(indices.size());
  torch::Tensor out = torch::zeros({b, kSegmentFrames, kGestureTrackDims});
  for (int64_t i = 0; i < b; ++i) {
    const SegmentView view = data_.segment(split, indices[size_t(i)]);
    if (view.clip < 0 || size_t(view.clip) >= clips_.size()) continue;
    const ClipWords& clip = clips_[size_t(view.clip)];
    if (config && config->segment_dropout > 0 && torch::rand({1}).item<double>() < config->segment_dropout) continue;
    std::vector<PlacedGesture> placed;
    for (size_t w = 0; w < clip.words.size(); ++w) {
      const int onset = clip.words[w].onset - view.first_frame;
      // Only words whose window reaches the segment's frames.
      if (onset + kGestureFollowFrames <= 0 || onset - kGestureLeadFrames >= kSegmentFrames) continue;
      const auto& candidates = candidates_[size_t(clip.first_word + int64_t(w))];
      if (candidates.empty()) continue;
      if (config && config->dropout > 0 && torch::rand({1}).item<double>() < config->dropout) continue;
      for (const RetrievedEntry& candidate : candidates)
        placed.push_back({motion_of(candidate.entry), entry_weight_[size_t(candidate.entry)], onset});
    }
    write_generator_track(place_gestures(placed, 0, kSegmentFrames, 1.f), out[i].data_ptr<float>());
  }
  return out;
}

double DatasetGestureMemory::same_word_share() const {
  int64_t words = 0, same = 0;
  for (const ClipWords& clip : clips_)
    for (size_t w = 0; w < clip.words.size(); ++w) {
      const auto& candidates = candidates_[size_t(clip.first_word + int64_t(w))];
      if (candidates.empty()) continue;
      ++words;
      same += entry_words_.at(size_t(entry_word_id_[size_t(candidates.front().entry)])) == clip.words[w].word;
    }
  return words ? double(same) / double(words) : 0.0;
}

const std::vector<RetrievedEntry>& DatasetGestureMemory::candidates_of(int32_t clip, size_t word) const {
  return candidates_.at(size_t(clips_.at(size_t(clip)).first_word + int64_t(word)));
}

}  // namespace gesturegen
