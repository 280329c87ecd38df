#pragma once
// The synthetic corpus's own random numbers: xoshiro256** seeded through splitmix64, with
// uniform reals and integers derived by fixed arithmetic. Never <random>'s distributions, whose
// output differs between standard libraries: the same seed must give byte-identical corpora on
// every machine.
#include <cstdint>
#include <vector>

namespace gesturegen {

class SyntheticRandom {
 public:
  explicit SyntheticRandom(uint64_t seed) {
    for (uint64_t& word : state_) word = splitmix64(seed);
  }
  // A stream for one part of the corpus (a clip, a speaker), independent of how many numbers
  // other parts drew.
  static SyntheticRandom stream(uint64_t seed, uint64_t part, uint64_t index) {
    uint64_t mixed = seed;
    splitmix64(mixed);
    return SyntheticRandom(mixed ^ (part * 0x9E3779B97F4A7C15ull) ^ (index * 0xD1B54A32D192ED03ull));
  }

  uint64_t next() {
    const uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double low, double high) { return low + (high - low) * uniform(); }
  // An integer in [0, n), n > 0 (Lemire's multiply-shift; the tiny bias is irrelevant here).
  int below(int n) { return static_cast<int>((static_cast<unsigned __int128>(next()) * static_cast<uint64_t>(n)) >> 64); }
  bool chance(double p) { return uniform() < p; }
  template <typename T>
  const T& pick(const std::vector<T>& items) { return items[below(static_cast<int>(items.size()))]; }
  // An index drawn with probability proportional to weights[i] (≥ 0, not all zero).
  int weighted(const std::vector<double>& weights) {
    double total = 0;
    for (double w : weights) total += w;
    double r = uniform() * total;
    for (size_t i = 0; i < weights.size(); ++i) {
      if (r < weights[i]) return static_cast<int>(i);
      r -= weights[i];
    }
    return static_cast<int>(weights.size()) - 1;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static uint64_t splitmix64(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t state_[4];
};

}  // namespace gesturegen
