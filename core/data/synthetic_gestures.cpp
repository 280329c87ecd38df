#include "core/data/synthetic_gestures.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace gesturegen {

namespace {

constexpr double kFps = 15.0;
constexpr double kSampleRate = 16000.0;
const ArmAngles kRest{8, 15, 25, 10};

// What one lexicon gesture does: where the arm goes, where the stroke starts from (as an
// offset from the target), which arms, and what the head and shoulders do meanwhile.
struct GestureSpec {
  ArmAngles target;
  ArmAngles pre_offset;  // pose at the stroke's start = target + pre_offset
  bool both_arms = false;
  double nod = 3;        // head pitch pulse at the stroke, degrees
  double head_pitch = 0; // held while the gesture is held
  double head_yaw = 0;   // held (towards the gesturing arm's side), degrees
  double shrug = 0;
  double wave = 0;       // sideways azimuth oscillation during the hold, degrees
};

GestureSpec lexicon_gesture(WordClass c, int ordinal, SyntheticRandom& random) {
  GestureSpec g;
  switch (c) {
    case WordClass::Self: g.target = {18, -15, 122, 45}; g.pre_offset = {6, 0, -30, 0}; break;
    case WordClass::Addressee: g.target = {50, 15, 35, 10}; g.pre_offset = {-10, 0, 35, 0}; break;
    case WordClass::Deixis:
      g.target = {72, random.uniform(15, 55), 8, 0}; g.pre_offset = {-12, 0, 40, 0}; g.head_yaw = 8; break;
    case WordClass::SizeBig: g.target = {45, 72, 35, 0}; g.pre_offset = {0, -45, 25, 0}; g.both_arms = true; break;
    case WordClass::SizeSmall: g.target = {32, 5, 95, 35}; g.pre_offset = {0, 30, -20, 0}; g.both_arms = true; break;
    case WordClass::Negation: g.target = {35, 20, 75, 10}; g.pre_offset = {5, 0, 0, 0}; g.wave = 18; break;
    case WordClass::Enumeration:
      g.target = {32, -5 + 18.0 * std::clamp(ordinal - 1, 0, 3), 90, 25}; g.pre_offset = {10, 0, -15, 0}; break;
    case WordClass::Emphasis:
      g.target = {24, 25, 85, 15}; g.pre_offset = {20, 0, -12, 0}; g.both_arms = true; g.nod = 7; break;
    case WordClass::Question:
      g.target = {25, 45, 92, -10}; g.pre_offset = {-6, -12, -20, 0}; g.both_arms = true;
      g.shrug = 0.7; g.head_pitch = -5; g.nod = 0; break;
    default: break;
  }
  return g;
}

bool is_lexicon_class(WordClass c) { return c != WordClass::Function && c != WordClass::Content; }

ArmAngles add(const ArmAngles& a, const ArmAngles& b, double scale = 1.0) {
  return {a.elevation + scale * b.elevation, a.azimuth + scale * b.azimuth, a.elbow + scale * b.elbow,
          a.swivel + scale * b.swivel};
}
ArmAngles lerp(const ArmAngles& a, const ArmAngles& b, double w) {
  return {a.elevation + w * (b.elevation - a.elevation), a.azimuth + w * (b.azimuth - a.azimuth),
          a.elbow + w * (b.elbow - a.elbow), a.swivel + w * (b.swivel - a.swivel)};
}
// Excursion from rest scaled by the speaker's amplitude.
ArmAngles scaled_from_rest(const ArmAngles& target, double amplitude) {
  return add(kRest, add(target, kRest, -1.0), amplitude);
}

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

struct Candidate {
  GesturePhrase phrase;
  GestureSpec spec;
  bool lexicon = false;
};

struct Key {
  double t;
  ArmAngles angles;
};

// Keyframes of one arm through its phrases (preparation, stroke, hold, retraction), with
// co-articulation: a phrase that starts before the last one has retracted moves there directly.
std::vector<Key> arm_keys(const std::vector<Candidate>& phrases, bool left) {
  std::vector<Key> keys{{0.0, kRest}};
  struct Pending {
    double hold_end, retract_end;
    ArmAngles target;
  };
  std::optional<Pending> pending;
  for (const Candidate& c : phrases) {
    const GesturePhrase& p = c.phrase;
    if (!(left ? p.left : p.right)) continue;
    double prep = std::max(p.prep_start_s, keys.back().t + 0.02);
    if (pending) {
      if (prep >= pending->retract_end + 0.1) {
        keys.push_back({pending->hold_end, pending->target});
        keys.push_back({pending->retract_end, kRest});
      } else if (prep >= pending->hold_end) {
        keys.push_back({pending->hold_end, pending->target});
      }
      prep = std::max(prep, keys.back().t + 0.02);
      keys.push_back({prep, pending ? (prep >= pending->retract_end ? kRest : pending->target) : kRest});
    } else {
      keys.push_back({prep, kRest});
    }
    const double stroke_start = std::max(p.stroke_start_s, prep + 0.06);
    const double stroke_end = std::max(p.stroke_end_s, stroke_start + 0.08);
    keys.push_back({stroke_start, add(c.spec.target, c.spec.pre_offset)});
    keys.push_back({stroke_end, c.spec.target});
    pending = Pending{std::max(p.hold_end_s, stroke_end + 0.02), std::max(p.retract_end_s, p.hold_end_s + 0.1),
                      c.spec.target};
  }
  if (pending) {
    keys.push_back({pending->hold_end, pending->target});
    keys.push_back({pending->retract_end, kRest});
  }
  return keys;
}

ArmAngles evaluate(const std::vector<Key>& keys, double t) {
  if (t <= keys.front().t) return keys.front().angles;
  for (size_t i = 1; i < keys.size(); ++i)
    if (t < keys[i].t) {
      const double span = keys[i].t - keys[i - 1].t;
      return lerp(keys[i - 1].angles, keys[i].angles, span > 0 ? smoothstep((t - keys[i - 1].t) / span) : 1.0);
    }
  return keys.back().angles;
}

// 0 before the preparation, rising to 1 at the stroke's end, 1 through the hold, back to 0 at
// the end of the retraction.
double phrase_envelope(const GesturePhrase& p, double t) {
  if (t < p.prep_start_s || t > p.retract_end_s) return 0;
  if (t < p.stroke_end_s) return smoothstep((t - p.prep_start_s) / std::max(1e-3, p.stroke_end_s - p.prep_start_s));
  if (t <= p.hold_end_s) return 1;
  return 1 - smoothstep((t - p.hold_end_s) / std::max(1e-3, p.retract_end_s - p.hold_end_s));
}

double pulse(double t, double centre, double width) {
  const double x = (t - centre) / width;
  return std::exp(-x * x);
}

}  // namespace

nlohmann::json SpeakerStyle::to_json() const {
  nlohmann::json rates = nlohmann::json::object();
  for (int c = 0; c < kWordClassCount; ++c)
    if (is_lexicon_class(static_cast<WordClass>(c))) rates[word_class_name(static_cast<WordClass>(c))] = gesture_rate[c];
  return {{"id", id},
          {"voice", voice.voice},
          {"words_per_minute", voice.words_per_minute},
          {"pitch", voice.pitch},
          {"amplitude", amplitude},
          {"tempo", tempo},
          {"handedness", right_handed ? "right" : "left"},
          {"two_handed", two_handed},
          {"beat_rate", beat_rate},
          {"gesture_rate", rates},
          {"favourite", word_class_name(favourite)},
          {"beat_space", {beat_space.elevation, beat_space.azimuth, beat_space.elbow, beat_space.swivel}},
          {"sway", sway}};
}

nlohmann::json GesturePhrase::to_json() const {
  return {{"gesture", gesture},          {"word", word},
          {"arms", left && right ? "both" : (left ? "left" : "right")},
          {"prep_start", prep_start_s},  {"stroke_start", stroke_start_s},
          {"stroke_end", stroke_end_s},  {"hold_end", hold_end_s},
          {"retract_end", retract_end_s}, {"amplitude", amplitude}};
}

SpeakerStyle make_speaker(uint64_t seed, int speaker) {
  SyntheticRandom random = SyntheticRandom::stream(seed, 1, static_cast<uint64_t>(speaker));
  static const std::vector<std::string> voices = {"en-us", "en", "en-us+f3", "en+m3", "en-us+m1", "en-gb-x-rp+f2",
                                                  "en-029", "en-gb-scotland+m4"};
  SpeakerStyle style;
  style.id = speaker;
  // The first speakers take distinct voices; later ones draw.
  style.voice.voice = speaker < static_cast<int>(voices.size()) ? voices[speaker] : random.pick(voices);
  style.voice.words_per_minute = 135 + random.below(51);
  style.voice.pitch = 25 + random.below(51);
  style.amplitude = random.uniform(0.7, 1.3);
  style.tempo = random.uniform(0.8, 1.25);
  style.right_handed = speaker % 4 != 3;  // every fourth speaker is left-handed
  style.two_handed = random.uniform(0.1, 0.5);
  style.beat_rate = random.uniform(0.5, 0.95);
  for (int c = 0; c < kWordClassCount; ++c) style.gesture_rate[c] = is_lexicon_class(static_cast<WordClass>(c)) ? random.uniform(0.55, 0.95) : 0.0;
  static const std::vector<WordClass> favourites = {WordClass::Self, WordClass::Addressee, WordClass::Deixis,
                                                    WordClass::SizeBig, WordClass::Negation, WordClass::Emphasis,
                                                    WordClass::Question, WordClass::Enumeration};
  style.favourite = favourites[speaker % favourites.size()];
  style.gesture_rate[static_cast<int>(style.favourite)] = 1.0;
  style.beat_space = {random.uniform(18, 30), random.uniform(5, 35), random.uniform(70, 95), random.uniform(10, 30)};
  style.sway = random.uniform(0.6, 1.4);
  return style;
}

std::vector<double> frame_energy(const std::vector<float>& samples, int frames) {
  std::vector<double> energy(frames, 0.0);
  const int half = static_cast<int>(kSampleRate / kFps / 2);
  double peak = 0;
  for (int f = 0; f < frames; ++f) {
    const long centre = std::lround(f * kSampleRate / kFps);
    const long first = std::max(0L, centre - half), last = std::min<long>(static_cast<long>(samples.size()), centre + half);
    double sum = 0;
    for (long i = first; i < last; ++i) sum += double(samples[i]) * samples[i];
    energy[f] = last > first ? std::sqrt(sum / (last - first)) : 0.0;
    peak = std::max(peak, energy[f]);
  }
  if (peak > 0)
    for (double& e : energy) e /= peak;
  return energy;
}

GestureTrack synthesise_gestures(const std::vector<GestureWord>& words, int frames, const SpeakerStyle& style,
                                 SyntheticRandom& random) {
  const double tempo = style.tempo;
  // 1. Candidates from the words.
  std::vector<Candidate> candidates;
  int enumeration = 0;
  for (const GestureWord& w : words) {
    const WordClass c = w.word.word_class;
    Candidate candidate;
    GesturePhrase& p = candidate.phrase;
    p.word = w.word.text;
    const bool dominant_right = style.right_handed != random.chance(0.15);
    if (is_lexicon_class(c)) {
      if (!random.chance(style.gesture_rate[static_cast<int>(c)])) continue;
      if (c == WordClass::Enumeration) enumeration = w.word.ordinal > 0 ? w.word.ordinal : enumeration + 1;
      candidate.spec = lexicon_gesture(c, enumeration, random);
      const double amplitude = std::clamp(style.amplitude * (c == style.favourite ? 1.2 : 1.0), 0.6, 1.45);
      candidate.spec.target = scaled_from_rest(candidate.spec.target, amplitude);
      p.gesture = word_class_name(c);
      p.amplitude = amplitude;
      candidate.lexicon = true;
      const bool two = candidate.spec.both_arms ||
                       ((c == WordClass::Addressee || c == WordClass::Self || c == WordClass::Negation) &&
                        random.chance(style.two_handed));
      p.left = two || !dominant_right;
      p.right = two || dominant_right;
      p.stroke_start_s = w.start_s - 0.08;
      p.stroke_end_s = p.stroke_start_s + 0.22 * tempo;
      p.prep_start_s = p.stroke_start_s - 0.4 * tempo;
      p.hold_end_s = std::max(w.end_s, p.stroke_end_s) + 0.2 * tempo;
      p.retract_end_s = p.hold_end_s + 0.5 * tempo;
    } else if (c == WordClass::Content && w.energy >= kStressThreshold && random.chance(style.beat_rate)) {
      const double a = std::clamp(style.amplitude * w.energy, 0.0, 1.4);
      ArmAngles base = {style.beat_space.elevation + random.uniform(-4, 4), style.beat_space.azimuth + random.uniform(-6, 6),
                        style.beat_space.elbow + random.uniform(-6, 6), style.beat_space.swivel};
      // The stroke is a downward flick of the forearm whose size follows the speech energy.
      candidate.spec.target = add(base, {-6.0 * a, 0, 14.0 * a, 0});
      candidate.spec.pre_offset = {14.0 * a, 0, -30.0 * a, 0};
      candidate.spec.nod = 4.0 * a;
      p.gesture = "beat";
      p.amplitude = a;
      const bool two = random.chance(style.two_handed * 0.6);
      p.left = two || !dominant_right;
      p.right = two || dominant_right;
      p.stroke_start_s = w.start_s - 0.04;
      p.stroke_end_s = p.stroke_start_s + 0.15;
      p.prep_start_s = p.stroke_start_s - 0.3 * tempo;
      p.hold_end_s = p.stroke_end_s + 0.1;
      p.retract_end_s = p.hold_end_s + 0.45 * tempo;
    } else {
      continue;
    }
    candidates.push_back(candidate);
  }
  // 2. One stroke at a time: a later stroke must start after the last one ended; a lexicon
  // gesture displaces a beat it collides with.
  std::vector<Candidate> phrases;
  for (const Candidate& c : candidates) {
    if (!phrases.empty() && c.phrase.stroke_start_s < phrases.back().phrase.stroke_end_s + 0.12) {
      if (c.lexicon && !phrases.back().lexicon) phrases.back() = c;
      continue;
    }
    phrases.push_back(c);
  }
  // 3. Arm keyframes, then every frame: arms + waves + idle sway, torso, head; plausibility.
  const std::vector<Key> left_keys = arm_keys(phrases, true);
  const std::vector<Key> right_keys = arm_keys(phrases, false);
  double phase[8];
  for (double& p : phase) p = random.uniform(0, 2 * M_PI);
  const double sway = style.sway;

  GestureTrack track;
  track.dir_vecs.resize(frames, ted10::kPoseDims);
  for (int f = 0; f < frames; ++f) {
    const double t = f / kFps;
    SyntheticPose pose;
    pose.left = evaluate(left_keys, t);
    pose.right = evaluate(right_keys, t);
    pose.left.elevation += 2.0 * sway * std::sin(2 * M_PI * t / 4.3 + phase[0]);
    pose.left.elbow += 3.0 * sway * std::sin(2 * M_PI * t / 5.1 + phase[1]);
    pose.right.elevation += 2.0 * sway * std::sin(2 * M_PI * t / 4.7 + phase[2]);
    pose.right.elbow += 3.0 * sway * std::sin(2 * M_PI * t / 5.5 + phase[3]);
    pose.lean_forward = 2.0 + 1.0 * sway * std::sin(2 * M_PI * t / 3.8 + phase[4]);  // breathing
    pose.lean_side = 1.2 * sway * std::sin(2 * M_PI * t / 8.5 + phase[5]);
    pose.head_pitch = 1.5 * std::sin(2 * M_PI * t / 5.7 + phase[6]);
    pose.head_yaw = 3.0 * sway * std::sin(2 * M_PI * t / 10.3 + phase[7]);
    for (const Candidate& c : phrases) {
      const GesturePhrase& p = c.phrase;
      const double envelope = phrase_envelope(p, t);
      if (envelope <= 0) continue;
      const double side_sign = p.left && !p.right ? 1.0 : (p.right && !p.left ? -1.0 : 0.0);
      pose.head_pitch += c.spec.nod * pulse(t, p.stroke_end_s, 0.12) + c.spec.head_pitch * envelope;
      pose.head_yaw += c.spec.head_yaw * side_sign * envelope;
      pose.shrug += c.spec.shrug * envelope;
      if (c.spec.wave > 0 && t >= p.stroke_start_s && t <= p.hold_end_s + 0.2) {
        const double wave = c.spec.wave * style.amplitude * envelope * std::sin(2 * M_PI * 2.5 * (t - p.stroke_start_s));
        if (p.left) pose.left.azimuth += wave;
        if (p.right) pose.right.azimuth += wave;
        pose.head_yaw += 0.35 * wave;
      }
    }
    pose.shrug = std::clamp(pose.shrug, 0.0, 1.0);
    pose.left = make_plausible(pose.left, Side::Left, kRest);
    pose.right = make_plausible(pose.right, Side::Right, kRest);
    track.dir_vecs.row(f) = synthetic_dir_vecs(pose);
  }
  for (const Candidate& c : phrases) track.phrases.push_back(c.phrase);
  return track;
}

}  // namespace gesturegen
