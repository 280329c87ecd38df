#pragma once
// Where dataset clips come from (docs/datasets.md). Three source forms, all giving the same
// thing: ted10 dir-vecs at 15 fps in the dataset frame, 16 kHz mono speech and a timed transcript.
//   synth       the synthetic corpus: corpus.json + NAME.wav / NAME.json / NAME.clip.json
//   ted-export  scripts/export_ted.py's output: ted_export.json + the same three files per clip
//   bvh-wav     BEAT/GENEA form: STEM.bvh + STEM.wav + STEM.TextGrid (or STEM.json); optional
//               bonemap.json (else joint names are detected) and speakers.json {"STEM": "who"}
//               (else the speaker is STEM up to its first '_', BEAT's speaker id)
// `auto` picks synth when corpus.json exists, ted-export when ted_export.json exists, bvh-wav
// when any .bvh exists.
#include <filesystem>
#include <string>
#include <vector>

#include "core/audio/audio_io.h"
#include "core/skeleton/pose_sequence.h"
#include "core/text/timed_word.h"

namespace gesturegen {

// How far a clip's motion and its audio may differ in length, seconds.
constexpr double kMaxLengthMismatchS = 0.5;

struct SourceClipRef {
  std::string name;     // file stem
  std::string speaker;  // speaker name
};

struct DatasetSource {
  std::filesystem::path folder;
  std::string format;                // "synth", "ted-export" or "bvh-wav"
  std::vector<SourceClipRef> clips;  // sorted by name
};

struct LoadedClip {
  PoseSequence dir_vecs;  // 15 fps, dataset frame
  MonoAudio audio;        // 16 kHz mono
  Transcript transcript;
};

// Lists the clips of a source folder. format: "auto", "synth", "ted-export" or "bvh-wav".
// Throws InputError for a missing folder, an unknown format, a folder of no recognisable form,
// a WAV without a transcript, a clip without its WAV.
DatasetSource find_dataset_source(const std::filesystem::path& folder, const std::string& format);

// Loads and checks one clip: fps 15 (BVH resampled), lengths of motion and audio within
// kMaxLengthMismatchS, transcript within the audio. Throws InputError naming the file.
LoadedClip load_source_clip(const DatasetSource& source, const SourceClipRef& clip);

}  // namespace gesturegen
