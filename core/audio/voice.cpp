#include "core/audio/voice.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/audio/espeak_process.h"
#include "core/common/input_error.h"

namespace gesturegen {

namespace {

// What the voice process sends back through the pipe: a header, the 16-bit samples at
// espeak-ng's native rate, then one record per espeakEVENT_WORD event, in the order spoken.
enum class ChildStatus : int32_t { kOk = 0, kInitFailed = 1, kUnknownVoice = 2, kSynthFailed = 3 };

struct ChildHeader {
  ChildStatus status = ChildStatus::kOk;
  int32_t sample_rate = 0;
  uint64_t samples = 0;
  uint64_t words = 0;
};

struct WordEvent {
  int32_t text_position = 0;   // 1-based code-point index into the text (espeak-ng's convention)
  int32_t length = 0;          // code points
  int32_t audio_position = 0;  // ms from the first sample
};

// Only ever touched inside the espeak-ng process, so plain globals are fine: espeak-ng's callback
// takes no context pointer that would survive to every call.
std::vector<int16_t> g_child_samples;
std::vector<WordEvent> g_child_words;

int collect_synthesis(short* wav, int count, espeak_EVENT* events) {
  if (wav && count > 0) g_child_samples.insert(g_child_samples.end(), wav, wav + count);
  for (; events && events->type != espeakEVENT_LIST_TERMINATED; ++events)
    if (events->type == espeakEVENT_WORD)
      g_child_words.push_back({events->text_position, events->length, events->audio_position});
  return 0;  // continue
}

// Runs in the espeak-ng process: synthesise from espeak-ng's pristine state and pack the
// answer (header, samples, word events).
std::string run_voice_process(const std::string& text, const VoiceSettings& settings) {
  ChildHeader header;
  const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 100, nullptr, espeakINITIALIZE_DONT_EXIT);
  if (rate <= 0) {
    header.status = ChildStatus::kInitFailed;
  } else {
    header.sample_rate = rate;
    espeak_SetSynthCallback(collect_synthesis);
    if (espeak_SetVoiceByName(settings.voice.c_str()) != EE_OK) {
      header.status = ChildStatus::kUnknownVoice;
    } else {
      espeak_SetParameter(espeakRATE, settings.words_per_minute, 0);
      espeak_SetParameter(espeakPITCH, settings.pitch, 0);
      if (espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr,
                       nullptr) != EE_OK)
        header.status = ChildStatus::kSynthFailed;
    }
  }
  header.samples = g_child_samples.size();
  header.words = g_child_words.size();
  std::string answer(reinterpret_cast<const char*>(&header), sizeof header);
  answer.append(reinterpret_cast<const char*>(g_child_samples.data()), g_child_samples.size() * sizeof(int16_t));
  answer.append(reinterpret_cast<const char*>(g_child_words.data()), g_child_words.size() * sizeof(WordEvent));
  return answer;
}

struct Synthesis {
  int sample_rate = 0;
  std::vector<int16_t> samples;
  std::vector<WordEvent> words;
};

Synthesis synthesise_in_child(const std::string& text, const VoiceSettings& settings) {
  const std::string received =
      run_espeak_process([&] { return run_voice_process(text, settings); }, "voice");
  ChildHeader header;
  if (received.size() < sizeof header) throw std::runtime_error("voice: the espeak-ng process died without an answer");
  std::memcpy(&header, received.data(), sizeof header);
  const size_t expected = sizeof header + header.samples * sizeof(int16_t) + header.words * sizeof(WordEvent);
  if (received.size() != expected) throw std::runtime_error("voice: the espeak-ng process sent a truncated answer");
  switch (header.status) {
    case ChildStatus::kOk: break;
    case ChildStatus::kInitFailed:
      throw std::runtime_error("voice: espeak-ng could not be initialised (is espeak-ng-data installed?)");
    case ChildStatus::kUnknownVoice:
      throw InputError("voice", "", "'" + settings.voice + "' is not an espeak-ng voice (try 'en-us')");
    case ChildStatus::kSynthFailed: throw std::runtime_error("voice: espeak-ng could not synthesise the text");
  }
  Synthesis result;
  result.sample_rate = header.sample_rate;
  result.samples.resize(header.samples);
  result.words.resize(header.words);
  const char* cursor = received.data() + sizeof header;
  std::memcpy(result.samples.data(), cursor, header.samples * sizeof(int16_t));
  cursor += header.samples * sizeof(int16_t);
  std::memcpy(result.words.data(), cursor, header.words * sizeof(WordEvent));
  return result;
}

// Byte offset of each code point of UTF-8 `text`, plus text.size() at the end.
std::vector<size_t> code_point_offsets(const std::string& text) {
  std::vector<size_t> offsets;
  for (size_t i = 0; i < text.size(); ++i)
    if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) offsets.push_back(i);
  offsets.push_back(text.size());
  return offsets;
}

std::string trimmed(const std::string& s) {
  const char* space = " \t\r\n\f\v";
  const size_t first = s.find_first_not_of(space);
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(space) - first + 1);
}

struct WordSpan {
  size_t first_code_point = 0, end_code_point = 0;
  double start_s = 0;
};

// One span per written word, folding espeak-ng's extra events inside a token (see voice.h).
std::vector<WordSpan> word_spans(const std::vector<WordEvent>& events, size_t code_points) {
  std::vector<WordSpan> spans;
  for (const WordEvent& event : events) {
    const size_t first = std::min<size_t>(static_cast<size_t>(std::max(event.text_position - 1, 0)), code_points);
    const size_t end = std::min<size_t>(first + static_cast<size_t>(std::max(event.length, 0)), code_points);
    if (!spans.empty() && first < spans.back().end_code_point) {
      spans.back().end_code_point = std::max(spans.back().end_code_point, end);
      continue;
    }
    const double start_s = std::max(event.audio_position / 1000.0, spans.empty() ? 0.0 : spans.back().start_s);
    spans.push_back({first, end, start_s});
  }
  return spans;
}

// The end of the last sample at or above the silence threshold in [first, boundary), or
// `boundary` when the whole range is silent.
size_t end_of_sound(const std::vector<float>& samples, size_t first, size_t boundary) {
  for (size_t k = boundary; k > first; --k)
    if (std::fabs(samples[k - 1]) >= kVoiceSilenceThreshold) return k;
  return boundary;
}

}  // namespace

SpokenText speak(const std::string& text, const VoiceSettings& settings) {
  if (trimmed(text).empty()) throw InputError("text", "", "is empty: there is nothing to speak");
  if (settings.words_per_minute < espeakRATE_MINIMUM || settings.words_per_minute > espeakRATE_MAXIMUM)
    throw InputError("words_per_minute", "",
                     "must be between " + std::to_string(espeakRATE_MINIMUM) + " and " +
                         std::to_string(espeakRATE_MAXIMUM) + ", got " + std::to_string(settings.words_per_minute));
  if (settings.pitch < 0 || settings.pitch > 100)
    throw InputError("pitch", "", "must be between 0 and 100, got " + std::to_string(settings.pitch));
  if (settings.voice.empty()) throw InputError("voice", "", "is empty (try 'en-us')");

  const Synthesis synthesis = synthesise_in_child(text, settings);
  MonoAudio native;
  native.sample_rate = synthesis.sample_rate;
  native.samples.resize(synthesis.samples.size());
  for (size_t i = 0; i < synthesis.samples.size(); ++i) native.samples[i] = synthesis.samples[i] / 32768.0f;

  SpokenText spoken;
  spoken.audio = resample(native, kModelSampleRate);
  const std::vector<float>& samples = spoken.audio.samples;
  const double rate = spoken.audio.sample_rate;

  const std::vector<size_t> offsets = code_point_offsets(text);
  std::vector<WordSpan> spans = word_spans(synthesis.words, offsets.size() - 1);
  // Drop spans that name no visible characters (espeak-ng may point at a space).
  spans.erase(std::remove_if(spans.begin(), spans.end(),
                             [&](const WordSpan& s) {
                               return trimmed(text.substr(offsets[s.first_code_point],
                                                          offsets[s.end_code_point] - offsets[s.first_code_point]))
                                   .empty();
                             }),
              spans.end());
  if (spans.empty()) throw InputError("text", "", "has no word espeak-ng can speak");

  const auto to_sample = [&](double seconds) {
    return std::min(samples.size(), static_cast<size_t>(std::llround(std::max(seconds, 0.0) * rate)));
  };
  for (size_t i = 0; i < spans.size(); ++i) {
    const WordSpan& span = spans[i];
    const size_t first = to_sample(span.start_s);
    const size_t boundary = i + 1 < spans.size() ? to_sample(spans[i + 1].start_s) : samples.size();
    double end_s = double(boundary > first ? end_of_sound(samples, first, boundary) : boundary) / rate;
    end_s = std::max(end_s, span.start_s + 1.0 / rate);  // never an empty word
    const size_t byte_first = offsets[span.first_code_point];
    TimedWord word;
    word.word = trimmed(text.substr(byte_first, offsets[span.end_code_point] - byte_first));
    word.start_s = span.start_s;
    word.end_s = end_s;
    spoken.transcript.push_back(std::move(word));
  }
  return spoken;
}

}  // namespace gesturegen
