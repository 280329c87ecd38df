#pragma once
// The log-Mel front end, numerically matching librosa 0.7 as the TED reference used it
// (DESIGN §8; ai4r/Gesture-Generation-from-Trimodal-Context, scripts/utils/data_utils.py,
// requirements.txt pins librosa==0.7.2):
//   S = melspectrogram(y, sr=16000, n_fft=1024, hop_length=512, n_mels=128, power=2)
//   log_mel = power_to_db(S, ref=np.max, top_db=80)
// Exactly:
//   1. Pad: centre the frames (center=True) by padding n_fft/2 = 512 samples at each end with
//      *reflect* padding (numpy 'reflect': the edge sample is not repeated). librosa ≥ 0.10
//      defaults to pad_mode='constant' (zeros); the TED features were made with 0.7, whose
//      default is 'reflect', so reflect it is.
//   2. Frames: T = 1 + floor(n / 512) for n samples; frame t covers padded samples
//      [512·t, 512·t + 1024), i.e. it is centred on input sample 512·t.
//   3. Window: periodic Hann, w[k] = 0.5 − 0.5·cos(2πk/1024) (scipy get_window('hann', 1024)).
//   4. Power spectrum |X[k]|², k = 0 … 512, of the windowed frame (unscaled DFT, RealFft).
//   5. Mel: the 128 Slaney filters of mel_filterbank.h, 0–8000 Hz, Slaney area normalisation.
//   6. dB: 10·log10(max(S, 1e-10)) − 10·log10(max(max_all(S), 1e-10)), then every value below
//      (max of the result − 80) is raised to it. The maximum is 0 dB, the floor −80 dB; an
//      all-silent input gives all 0 dB (as librosa does).
// Arithmetic is in double (librosa uses float32); the values are returned as float.
//
// Segments. A 34-frame pose segment at 15 fps lasts 36,266.7 samples; log_mel() of those
// samples alone gives 1 + floor(36266/512) = 71 frames, but DESIGN §4 and the TED reference
// use 70: the reference computes the log-Mel of the whole clip once and slices a fixed number
// of frames per segment, round((34/15·16000 − 1024)/512 + 1) = round(69.83) = 70 — the count of
// an *uncentred* STFT, kept while the frames come from the centred one
// (data_utils.calc_spectrogram_length_from_motion_length and data_preprocessor.py). We do the
// same: log_mel_frames_per_segment() gives the count, log_mel_frames_for_segment() the slice.
#include <cstddef>
#include <vector>

namespace gesturegen {

constexpr int kLogMelSampleRate = 16000;  // Hz; log_mel() expects audio at this rate
constexpr int kLogMelFftSize = 1024;      // samples per frame
constexpr int kLogMelHop = 512;           // samples between frame centres (32 ms)
constexpr int kLogMelBands = 128;
constexpr double kLogMelMaxHz = 8000.0;
constexpr double kLogMelTopDb = 80.0;
constexpr double kLogMelAmin = 1e-10;  // power floor before the log

struct LogMelSpectrogram {
  int mels = kLogMelBands;
  int frames = 0;
  std::vector<float> values;  // mels × frames, row-major: values[m * frames + t], dB in [−80, 0]
  float at(int mel, int frame) const { return values[static_cast<std::size_t>(mel) * frames + frame]; }
};

// Frames log_mel() gives for n samples: 1 + floor(n / 512).
int log_mel_frame_count(std::size_t samples);

// samples: 16 kHz mono. Throws InputError for empty input or a non-finite sample.
LogMelSpectrogram log_mel(const std::vector<float>& samples);

// Frames of log-Mel per pose segment, as the TED reference counts them:
//   round((segment_pose_frames / pose_fps · 16000 − 1024) / 512 + 1)   → 70 for 34 frames at 15 fps,
// with Python 3's round (halves to even), as the reference computes it.
int log_mel_frames_per_segment(int segment_pose_frames, double pose_fps);

// The log-Mel frames of one pose segment, sliced from the log-Mel of the whole clip exactly as
// the TED reference does (data_preprocessor.py):
//   first = floor(first_pose_frame / clip_pose_frames · clip.frames)
//   count = log_mel_frames_per_segment(segment_pose_frames, pose_fps)
//   result frame j = clip frame first + j; frames past the clip's end come from numpy
//   'symmetric' padding of the clip (mirrored, edge frame repeated: T, T+1, … → T−1, T−2, …).
// first_pose_frame and clip_pose_frames count pose frames at pose_fps. For a lone segment's
// audio (a window at generation time), pass log_mel(window) with first_pose_frame 0 and
// clip_pose_frames = segment_pose_frames: that keeps the first 70 of its 71 frames.
// Throws InputError for an empty clip, clip_pose_frames ≤ 0, first_pose_frame outside
// [0, clip_pose_frames), or a segment of ≤ 0 frames.
LogMelSpectrogram log_mel_frames_for_segment(const LogMelSpectrogram& clip, int first_pose_frame,
                                             int clip_pose_frames, int segment_pose_frames = 34,
                                             double pose_fps = 15.0);

}  // namespace gesturegen
