#include "core/text/word_token.h"

#include "core/text/fnv1a_hash.h"
#include "core/text/frame_alignment.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

int64_t word_token(std::string_view word) {
  if (word == kPadToken) return 0;
  const uint64_t h = fnv1a_64(lower_case(word));
  const uint64_t folded = (h >> 32) ^ (h & 0xFFFFFFFFull);
  return 1 + int64_t(folded % uint64_t(kWordTokenCount - 1));
}

}  // namespace gesturegen
