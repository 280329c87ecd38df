// BERT's basic tokenization and WordPiece, on answers worked out by hand from the rules in
// bert_basic_tokenizer.h / wordpiece_tokenizer.h (Unicode facts from the Unicode Character
// Database: U+30AC decomposes to U+30AB U+3099, U+094D and U+0947 are Mn, U+093E is Mc, U+00AB
// is Pi, U+20AC is Sc). The real vocabulary's answers are checked against the reference
// tokenizer in tests/unit/model/test_minilm_reference.cpp.
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/text/bert_basic_tokenizer.h"
#include "core/text/segment_sentence.h"
#include "core/text/wordpiece_tokenizer.h"

using namespace gesturegen;
using Words = std::vector<std::string>;

namespace {
Words basic(const std::string& text, BertNormalisation n = {}) { return bert_basic_tokenize(text, n); }
}  // namespace

TEST(BertBasicTokenizer, LowerCasesAndSplitsPunctuationIntoWordsOfTheirOwn) {
  EXPECT_EQ(basic("Hello, World!"), (Words{"hello", ",", "world", "!"}));
  EXPECT_EQ(basic("don't e-mail"), (Words{"don", "'", "t", "e", "-", "mail"}));
  // ASCII symbols count as punctuation; a Unicode currency sign (Sc) does not.
  EXPECT_EQ(basic("$5+3=8"), (Words{"$", "5", "+", "3", "=", "8"}));
  EXPECT_EQ(basic("\u20ac5"), (Words{"\u20ac5"}));
  EXPECT_EQ(basic("\u00abquote\u00bb"), (Words{"\u00ab", "quote", "\u00bb"}));
  EXPECT_EQ(basic("3.14"), (Words{"3", ".", "14"}));
}

TEST(BertBasicTokenizer, StripsNonSpacingMarksAfterCanonicalDecomposition) {
  EXPECT_EQ(basic("Caf\u00e9 \u00c5ngstr\u00f6m na\u00efve"), (Words{"cafe", "angstrom", "naive"}));
  EXPECT_EQ(basic("\u30ac"), (Words{"\u30ab"}));              // ガ → カ (the dakuten is Mn)
  EXPECT_EQ(basic("\u0928\u092e\u0938\u094d\u0924\u0947"), (Words{"\u0928\u092e\u0938\u0924"}));  // Mn dropped
  EXPECT_EQ(basic("\u0915\u093e"), (Words{"\u0915\u093e"}));  // a spacing mark (Mc) stays
  EXPECT_EQ(basic("\u0130stanbul"), (Words{"istanbul"}));      // İ → I + U+0307 → i
}

TEST(BertBasicTokenizer, LowerCasesPerCodePointWithoutFinalSigma) {
  EXPECT_EQ(basic("\u039f\u0394\u039f\u03a3"), (Words{"\u03bf\u03b4\u03bf\u03c3"}));  // ΟΔΟΣ → οδοσ
  EXPECT_EQ(basic("\u041c\u043e\u0441\u043a\u0432\u0430"), (Words{"\u043c\u043e\u0441\u043a\u0432\u0430"}));
}

TEST(BertBasicTokenizer, GivesEachCjkIdeographAWordOfItsOwnButNotKana) {
  EXPECT_EQ(basic("\u6211\u7231ab\u4f60"), (Words{"\u6211", "\u7231", "ab", "\u4f60"}));
  EXPECT_EQ(basic("\u304b\u306a"), (Words{"\u304b\u306a"}));
  BertNormalisation no_cjk;
  no_cjk.split_cjk = false;
  EXPECT_EQ(basic("\u6211\u7231", no_cjk), (Words{"\u6211\u7231"}));
}

TEST(BertBasicTokenizer, DropsControlAndFormatCharactersAndSplitsAtAnyWhiteSpace) {
  EXPECT_EQ(basic("a\u200bb"), (Words{"ab"}));       // zero-width space: Cf, dropped
  EXPECT_EQ(basic("a\x07" "b"), (Words{"ab"}));      // bell: Cc, dropped
  EXPECT_EQ(basic("a\x0b" "b"), (Words{"ab"}));      // vertical tab: Cc, dropped before white space counts
  EXPECT_EQ(basic("a\tb\nc\r\nd"), (Words{"a", "b", "c", "d"}));
  EXPECT_EQ(basic("a\u00a0b\u3000c\u2028d"), (Words{"a", "b", "c", "d"}));
  EXPECT_EQ(basic(std::string("a\0b", 3)), (Words{"ab"}));
  EXPECT_TRUE(basic("  \t ").empty());
}

TEST(BertBasicTokenizer, KeepsCaseAndAccentsWhenTheConfigSaysSo) {
  BertNormalisation keep;
  keep.lower_case = false;
  keep.strip_accents = false;
  EXPECT_EQ(basic("Caf\u00e9!", keep), (Words{"Caf\u00e9", "!"}));
}

TEST(BertBasicTokenizer, RefusesInvalidUtf8) {
  EXPECT_THROW(basic("ab\xff"), InputError);
}

namespace {
// A tiny vocabulary: ids are line numbers.
const char* kVocab =
    "[PAD]\n[UNK]\n[CLS]\n[SEP]\n[MASK]\n"  // 0-4
    "un\n##aff\n##able\nuna\n##ffable\n"     // 5-9
    "play\n##ing\n!\nhello\n[\nmask\n]\n"    // 10-16
    "caf\n##e\n";                            // 17-18

WordPieceTokenizer tiny(int max_length = 256, int max_chars = 100) {
  WordPieceSettings s;
  s.max_length = max_length;
  s.max_input_chars_per_word = max_chars;
  return WordPieceTokenizer(kVocab, s, "tiny vocab");
}
using Ids = std::vector<int64_t>;
}  // namespace

TEST(WordPieceTokenizer, CutsWordsGreedilyLongestPieceFirst) {
  const auto t = tiny();
  // "una" is longer than "un", so "unaffable" is una + ##ffable, never un + ##aff + ##able.
  EXPECT_EQ(t.word_pieces("unaffable"), (Ids{8, 9}));
  EXPECT_EQ(t.word_pieces("playing"), (Ids{10, 11}));
  EXPECT_EQ(t.encode("Playing!"), (Ids{2, 10, 11, 12, 3}));
  EXPECT_EQ(t.encode("caf\u00e9"), (Ids{2, 17, 18, 3}));
}

TEST(WordPieceTokenizer, AWordWithAnUnmatchablePositionIsOneUnknownToken) {
  const auto t = tiny();
  EXPECT_EQ(t.word_pieces("playz"), (Ids{1}));
  EXPECT_EQ(t.encode("hello playz hello"), (Ids{2, 13, 1, 13, 3}));
}

TEST(WordPieceTokenizer, AWordLongerThanTheLimitIsUnknownWhateverItsPieces) {
  EXPECT_EQ(tiny(256, 7).word_pieces("playing"), (Ids{10, 11}));  // 7 code points: at the limit
  EXPECT_EQ(tiny(256, 6).word_pieces("playing"), (Ids{1}));        // over it
}

TEST(WordPieceTokenizer, CountsTheLimitInCodePointsNotBytes) {
  const auto t = tiny(256, 4);
  EXPECT_EQ(t.word_pieces("cafe"), (Ids{17, 18}));
  EXPECT_EQ(t.word_pieces("plays"), (Ids{1}));
}

TEST(WordPieceTokenizer, TruncatesToMaxLengthKeepingClsAndSep) {
  const auto t = tiny(5);
  EXPECT_EQ(t.encode("hello hello hello hello hello hello"), (Ids{2, 13, 13, 13, 3}));
  EXPECT_EQ(t.encode(""), (Ids{2, 3}));
}

TEST(WordPieceTokenizer, MatchesSpecialTokensWrittenInTheTextCaseSensitively) {
  const auto t = tiny();
  EXPECT_EQ(t.encode("hello [MASK]!"), (Ids{2, 13, 4, 12, 3}));
  EXPECT_EQ(t.encode("hello[SEP]hello"), (Ids{2, 13, 3, 13, 3}));
  EXPECT_EQ(t.encode("[mask]"), (Ids{2, 14, 15, 16, 3}));
}

TEST(WordPieceTokenizer, RefusesABadVocabulary) {
  EXPECT_THROW(WordPieceTokenizer("[PAD]\n[UNK]\n[UNK]\n", {}, "v"), InputError);
  try {
    WordPieceTokenizer("[PAD]\n[CLS]\n[SEP]\n[MASK]\n", {}, "v.txt");
    FAIL() << "a vocabulary without [UNK] was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unk_token"), std::string::npos) << e.what();
  }
}

TEST(WordPieceTokenizer, ReadsTheHuggingFaceTokenizerConfig) {
  const nlohmann::json config = {{"do_lower_case", true}, {"strip_accents", nullptr}, {"tokenize_chinese_chars", true},
                                 {"unk_token", "[UNK]"}, {"model_max_length", 512}, {"tokenizer_class", "BertTokenizer"}};
  const WordPieceSettings s = WordPieceTokenizer::settings_from_config(config, 256, 100, "cfg");
  EXPECT_TRUE(s.normalisation.lower_case);
  EXPECT_TRUE(s.normalisation.strip_accents);  // null: as do_lower_case
  EXPECT_EQ(s.max_length, 256);                // min(max_seq_length, model_max_length)
  nlohmann::json cased = config;
  cased["do_lower_case"] = false;
  EXPECT_FALSE(WordPieceTokenizer::settings_from_config(cased, 256, 100, "cfg").normalisation.strip_accents);
  nlohmann::json other = config;
  other["tokenizer_class"] = "XLMRobertaTokenizer";
  EXPECT_THROW(WordPieceTokenizer::settings_from_config(other, 256, 100, "cfg"), InputError);
  nlohmann::json never = config;
  never["never_split"] = {"[FOO]"};
  EXPECT_THROW(WordPieceTokenizer::settings_from_config(never, 256, 100, "cfg"), InputError);
}

TEST(SegmentSentence, OneWordPerRunOfFramesPausesDropped) {
  const std::string P;  // the pad
  EXPECT_EQ(segment_sentence({P, "I", "I", "think", P, P, "so", "so"}), "I think so");
  EXPECT_EQ(segment_sentence({"so", P, "so"}), "so so");  // a pause between makes two words
  EXPECT_EQ(segment_sentence({P, P, P}), "");
  EXPECT_EQ(segment_sentence({"Big,", "Big,", "big"}), "Big, big");  // kept as written
}
