#include "core/speech/script_check.h"

#include <cstdint>

#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

// matched[i] = the recognised word matched to script word i, or npos. Levenshtein alignment
// with unit costs; the traceback keeps one byte per cell (a 20-minute recording, ~3,000 words
// each side, needs 9 MB).
std::vector<size_t> match_words(const std::vector<std::string>& script, const std::vector<std::string>& heard) {
  const size_t n = script.size(), m = heard.size();
  enum : uint8_t { kDiagonal, kUp, kLeft };
  std::vector<uint8_t> move((n + 1) * (m + 1));
  std::vector<uint32_t> previous(m + 1), current(m + 1);
  for (size_t j = 0; j <= m; ++j) previous[j] = uint32_t(j), move[j] = kLeft;
  for (size_t i = 1; i <= n; ++i) {
    current[0] = uint32_t(i);
    move[i * (m + 1)] = kUp;
    for (size_t j = 1; j <= m; ++j) {
      const uint32_t diagonal = previous[j - 1] + (script[i - 1] == heard[j - 1] ? 0 : 1);
      const uint32_t up = previous[j] + 1, left = current[j - 1] + 1;
      uint8_t best = kDiagonal;
      uint32_t cost = diagonal;
      if (up < cost) best = kUp, cost = up;
      if (left < cost) best = kLeft, cost = left;
      current[j] = cost;
      move[i * (m + 1) + j] = best;
    }
    std::swap(previous, current);
  }
  std::vector<size_t> matched(n, std::string::npos);
  for (size_t i = n, j = m; i > 0 || j > 0;) {
    const uint8_t step = move[i * (m + 1) + j];
    if (i > 0 && j > 0 && step == kDiagonal) {
      if (script[i - 1] == heard[j - 1]) matched[i - 1] = j - 1;
      --i, --j;
    } else if (i > 0 && (j == 0 || step == kUp)) {
      --i;
    } else {
      --j;
    }
  }
  return matched;
}

std::vector<std::string> lowered(const Transcript& words) {
  std::vector<std::string> out;
  out.reserve(words.size());
  for (const TimedWord& w : words) out.push_back(lower_case(w.word));
  return out;
}

}  // namespace

ScriptCheck check_script(const Transcript& script, const Transcript& recognised) {
  ScriptCheck check;
  check.script_words = script.size();
  const std::vector<size_t> matched = match_words(lowered(script), lowered(recognised));
  std::vector<bool> recognised_matched(recognised.size(), false);
  for (const size_t j : matched)
    if (j != std::string::npos) recognised_matched[j] = true, ++check.heard_words;

  // Script runs are located by the recognised words matched just before and after them, which
  // holds whether or not the aligner could place the script.
  for (size_t i = 0; i < script.size();) {
    if (matched[i] != std::string::npos) {
      ++i;
      continue;
    }
    size_t end = i;
    while (end < script.size() && matched[end] == std::string::npos) ++end;
    if (end - i >= size_t(kMismatchRunWords)) {
      WordRun run{i, end, 0.0, recognised.empty() ? 0.0 : recognised.back().end_s};
      for (size_t p = i; p-- > 0;)
        if (matched[p] != std::string::npos) {
          run.start_s = recognised[matched[p]].end_s;
          break;
        }
      for (size_t q = end; q < script.size(); ++q)
        if (matched[q] != std::string::npos) {
          run.end_s = recognised[matched[q]].start_s;
          break;
        }
      check.unheard_script.push_back(run);
    }
    i = end;
  }
  for (size_t j = 0; j < recognised.size();) {
    if (recognised_matched[j]) {
      ++j;
      continue;
    }
    size_t end = j;
    while (end < recognised.size() && !recognised_matched[end]) ++end;
    if (end - j >= size_t(kMismatchRunWords))
      check.unscripted_speech.push_back({j, end, recognised[j].start_s, recognised[end - 1].end_s});
    j = end;
  }
  return check;
}

}  // namespace gesturegen
