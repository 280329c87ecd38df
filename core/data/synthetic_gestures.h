#pragma once
// The synthetic corpus's gestures, made from the words and the speech (docs/synthetic_corpus.md):
//   - rest pose with breathing and idle sway (torso, arms, head);
//   - beats on stressed content words (speech energy at the word ≥ kStressThreshold), their
//     stroke size proportional to that energy;
//   - a lexicon: each gesturing word class (self, addressee, deixis, size, negation,
//     enumeration, emphasis, question) has its own target arm angles, stroke and arms, timed
//     around the word: preparation → stroke (at the word onset) → hold (to the word end) →
//     retraction (to rest, or straight into the next gesture when it follows closely);
//   - per-speaker style: amplitude, tempo, handedness, two-handedness, how often each class
//     gestures, a favourite class, the beat-space pose, sway.
// Times are seconds of the clip's audio; frames are at 15 fps (frame f at f / 15 s).
#include <array>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/audio/voice.h"
#include "core/data/synthetic_pose.h"
#include "core/data/synthetic_random.h"
#include "core/data/synthetic_sentences.h"
#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

constexpr double kStressThreshold = 0.45;  // relative speech energy of a stressed word

struct SpeakerStyle {
  int id = 0;
  VoiceSettings voice;
  double amplitude = 1.0;   // scales every stroke and excursion from rest
  double tempo = 1.0;       // scales preparation/retraction durations (> 1 = slower)
  bool right_handed = true;
  double two_handed = 0.3;  // probability that a one-handed gesture uses both arms
  double beat_rate = 0.7;   // probability that a stressed content word gets a beat
  std::array<double, kWordClassCount> gesture_rate{};  // per word class: probability of its gesture
  WordClass favourite = WordClass::Deixis;              // always gestured, 20 % larger
  ArmAngles beat_space;     // where this speaker's beats happen
  double sway = 1.0;        // idle sway amplitude
  nlohmann::json to_json() const;
};

// Speaker k of a corpus made with `seed`; independent of how many speakers there are.
SpeakerStyle make_speaker(uint64_t seed, int speaker);

// A word of the clip with what the gestures need to know about it.
struct GestureWord {
  SyntheticWord word;
  double start_s = 0, end_s = 0;
  double energy = 0;  // peak relative speech energy in its first 0.3 s, 0..1
};

struct GesturePhrase {
  std::string gesture;  // "beat" or a word class name
  std::string word;
  bool left = false, right = false;
  double prep_start_s = 0, stroke_start_s = 0, stroke_end_s = 0, hold_end_s = 0, retract_end_s = 0;
  double amplitude = 0;
  nlohmann::json to_json() const;
};

struct GestureTrack {
  PoseSequence dir_vecs;  // frames × 27, dataset frame, unit vectors
  std::vector<GesturePhrase> phrases;
};

// Per-frame speech energy at 15 fps: RMS over 1/15 s around each frame time, divided by the
// clip's largest (0..1). samples: 16 kHz mono.
std::vector<double> frame_energy(const std::vector<float>& samples, int frames);

GestureTrack synthesise_gestures(const std::vector<GestureWord>& words, int frames, const SpeakerStyle& style,
                                 SyntheticRandom& random);

}  // namespace gesturegen
