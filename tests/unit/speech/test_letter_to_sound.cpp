// espeak-ng mnemonics → CMU phones, and the letter-to-sound fallback end to end.
#include <gtest/gtest.h>

#include "core/speech/letter_to_sound.h"

namespace gesturegen {
namespace {

TEST(EspeakToCmuPhones, MapsKnownPronunciations) {
  // espeak-ng's en-us answers for these words (espeak_TextToPhonemes), and the CMU dictionary's
  // pronunciations of the same words without stress marks.
  EXPECT_EQ(espeak_to_cmu_phones("f'aIv"), "F AY V");               // five
  EXPECT_EQ(espeak_to_cmu_phones("dZ'VdZ"), "JH AH JH");            // judge
  EXPECT_EQ(espeak_to_cmu_phones("tS'3:tS"), "CH ER CH");           // church
  EXPECT_EQ(espeak_to_cmu_phones("T'O:t"), "TH AO T");              // thought
  EXPECT_EQ(espeak_to_cmu_phones("h@l'oU"), "HH AH L OW");          // hello
  EXPECT_EQ(espeak_to_cmu_phones("w'O@m3"), "W AO R M ER");         // warmer
  EXPECT_EQ(espeak_to_cmu_phones("s'IN"), "S IH NG");               // sing
  EXPECT_EQ(espeak_to_cmu_phones("v'IZ@n"), "V IH ZH AH N");        // vision
  EXPECT_EQ(espeak_to_cmu_phones("b'V?n-"), "B AH T AH N");         // button: glottal stop, syllabic n
  EXPECT_EQ(espeak_to_cmu_phones("m'Et#@L"), "M EH T AH L");        // metal: flap, dark l
  EXPECT_EQ(espeak_to_cmu_phones("n'i@3"), "N IY R");               // near
}

TEST(EspeakToCmuPhones, MarksAloneGiveNoPhones) {
  EXPECT_EQ(espeak_to_cmu_phones(""), "");
  EXPECT_EQ(espeak_to_cmu_phones("',_ "), "");
}

TEST(LetterToSound, PronouncesWordsTheDictionaryLacks) {
  const std::vector<std::string> phones = letter_to_sound({"5", "gesturegen", "Zorblat"});
  ASSERT_EQ(phones.size(), 3u);
  EXPECT_EQ(phones[0], "F AY V");  // digits are read as they are said
  EXPECT_EQ(phones[1].rfind("JH EH S CH ER", 0), 0u) << phones[1];
  EXPECT_EQ(phones[2].rfind("Z AO R B L", 0), 0u) << phones[2];
  EXPECT_EQ(letter_to_sound({"5", "gesturegen", "Zorblat"}), phones);  // deterministic
  EXPECT_TRUE(letter_to_sound({}).empty());
}

}  // namespace
}  // namespace gesturegen
