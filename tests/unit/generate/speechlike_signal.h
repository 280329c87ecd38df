#pragma once
// A speech-like test signal for the generation tests: a 180 Hz tone whose loudness swells and
// fades 2.5 times a second, at 16 kHz.
#include <cmath>
#include <vector>

namespace gesturegen::test {

inline std::vector<float> speechlike(double seconds) {
  std::vector<float> s(size_t(seconds * 16000));
  for (size_t i = 0; i < s.size(); ++i) {
    const double t = double(i) / 16000;
    s[i] = float(0.3 * std::sin(2 * M_PI * 180 * t) * (0.5 + 0.5 * std::sin(2 * M_PI * 2.5 * t)));
  }
  return s;
}

}  // namespace gesturegen::test
