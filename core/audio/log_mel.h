#pragma once
// The log-Mel front end, numerically matching librosa (DESIGN §8):
//   S = melspectrogram(y, sr=16000, n_fft=1024, hop_length=512, n_mels=128, power=2)
//   log_mel = power_to_db(S, ref=np.max, top_db=80)
// Hann window, centred STFT with reflect padding, Slaney-scale mel filters with Slaney
// normalisation, 0–8 kHz. A 34-frame segment at 15 fps (36,267 samples) gives 70 frames.
#include <vector>

namespace gesturegen {

struct LogMelSpectrogram {
  int mels = 128;
  int frames = 0;
  std::vector<float> values;  // mels × frames, row-major: values[m * frames + t]
};

// samples: 16 kHz mono. Throws InputError for empty input.
LogMelSpectrogram log_mel(const std::vector<float>& samples);

}  // namespace gesturegen
