#include "core/data/synthetic_sentences.h"

#include <cctype>
#include <map>
#include <sstream>

namespace gesturegen {

namespace {

const std::vector<std::string> kNouns = {
    "idea", "problem", "city", "garden", "river", "machine", "story", "project", "market", "window",
    "teacher", "family", "music", "picture", "question", "answer", "journey", "planet", "engine", "letter",
    "bridge", "forest", "mountain", "system", "result", "morning", "company", "village", "language", "voice",
    "design", "future", "history", "number", "energy", "ocean", "moment", "reason", "friend", "world"};
const std::vector<std::string> kVerbs = {
    "build", "change", "find", "explain", "remember", "imagine", "follow", "carry", "open", "solve",
    "measure", "create", "discover", "improve", "share", "watch", "move", "hold", "learn", "visit",
    "choose", "design", "protect", "describe", "repair"};
const std::vector<std::string> kAdjectives = {
    "simple", "strange", "beautiful", "important", "difficult", "quiet", "modern", "ancient", "bright", "careful",
    "honest", "curious", "useful", "heavy", "gentle", "famous", "special", "different", "clever", "wonderful"};
const std::vector<std::string> kBig = {"big", "huge", "enormous", "wide", "massive", "everything", "whole"};
const std::vector<std::string> kSmall = {"small", "tiny", "little", "narrow", "slight"};
const std::vector<std::string> kDeixis = {"this", "that", "here", "there", "those"};
const std::vector<std::string> kEmphasis = {"really", "very", "absolutely", "truly", "totally"};
const std::vector<std::string> kQuestion = {"what", "why", "how", "where", "when"};
const std::vector<std::string> kOrdinals = {"first", "second", "third", "fourth"};

// Literal words of the templates that carry a gesture class.
const std::map<std::string, WordClass>& literal_classes() {
  static const std::map<std::string, WordClass> table = {
      {"i", WordClass::Self},        {"me", WordClass::Self},         {"my", WordClass::Self},
      {"we", WordClass::Self},       {"our", WordClass::Self},        {"you", WordClass::Addressee},
      {"your", WordClass::Addressee}, {"not", WordClass::Negation},   {"never", WordClass::Negation},
      {"no", WordClass::Negation},   {"nothing", WordClass::Negation}, {"then", WordClass::Enumeration},
      {"next", WordClass::Enumeration}, {"finally", WordClass::Enumeration}};
  return table;
}

// Slots: N noun, V verb, A adjective, B big, S small, D deictic, E emphasis, Q question word,
// O1/O2/O3 ordinals. Everything else is a literal word.
const std::vector<std::string> kTemplates = {
    "I think the N is E A",
    "you can V the N D",
    "we V a B N every morning",
    "this is not a S N",
    "O1 we V the N then we V the A N",
    "Q do you V the A N",
    "my N is E A",
    "I never V the N",
    "look at D A N over D",
    "you should V your A N",
    "the N was B and E A",
    "Q is the N so A",
    "we need to V the S N",
    "O1 V the N O2 V the N",
    "I V the B N with you",
    "nothing can V D A N",
    "Q did we V the A N",
    "you and I V the N together",
    "the A N is D",
    "O1 the N O2 the N and finally the N",
    "it is a S N but E A",
    "no one will V my A N",
    "D N is B",
    "can you V the N for me",
};

void add_slot(const std::string& slot, SyntheticRandom& random, SyntheticSentence& sentence) {
  auto word = [&](const std::vector<std::string>& list, WordClass c) {
    sentence.words.push_back({random.pick(list), c, 0});
  };
  if (slot == "N") return word(kNouns, WordClass::Content);
  if (slot == "V") return word(kVerbs, WordClass::Content);
  if (slot == "A") return word(kAdjectives, WordClass::Content);
  if (slot == "B") return word(kBig, WordClass::SizeBig);
  if (slot == "S") return word(kSmall, WordClass::SizeSmall);
  if (slot == "D") return word(kDeixis, WordClass::Deixis);
  if (slot == "E") return word(kEmphasis, WordClass::Emphasis);
  if (slot == "Q") {
    sentence.question = true;
    return word(kQuestion, WordClass::Question);
  }
  if (slot.size() == 2 && slot[0] == 'O') {
    const int ordinal = slot[1] - '0';
    sentence.words.push_back({kOrdinals[ordinal - 1], WordClass::Enumeration, ordinal});
    return;
  }
  std::string lower = slot;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const auto& literals = literal_classes();
  const auto it = literals.find(lower);
  sentence.words.push_back({lower, it == literals.end() ? WordClass::Function : it->second, 0});
}

// Chosen so that each keeps its class's meaning, is one plain word the voice says as written,
// and is none of the corpus's own words (a unit test checks the last).
const std::map<std::string, std::string> kSynonyms = {
    // self, addressee
    {"i", "myself"}, {"me", "myself"}, {"my", "mine"}, {"we", "ourselves"}, {"our", "ours"},
    {"you", "yourself"}, {"your", "yours"},
    // deixis
    {"this", "these"}, {"that", "yon"}, {"here", "hither"}, {"there", "yonder"}, {"those", "thither"},
    // size
    {"big", "gigantic"}, {"huge", "immense"}, {"enormous", "colossal"}, {"wide", "broad"}, {"massive", "vast"},
    {"everything", "all"}, {"whole", "entire"},
    {"small", "miniature"}, {"tiny", "minuscule"}, {"little", "wee"}, {"narrow", "slender"}, {"slight", "faint"},
    // negation
    {"no", "nope"}, {"not", "hardly"}, {"never", "nevermore"}, {"nothing", "nil"},
    // enumeration
    {"first", "firstly"}, {"second", "secondly"}, {"third", "thirdly"}, {"fourth", "fourthly"},
    {"then", "afterwards"}, {"next", "subsequently"}, {"finally", "lastly"},
    // emphasis
    {"really", "genuinely"}, {"very", "extremely"}, {"absolutely", "utterly"}, {"truly", "sincerely"},
    {"totally", "completely"},
    // question
    {"what", "which"}, {"why", "wherefore"}, {"how", "howsoever"}, {"where", "whereabouts"}, {"when", "whenever"},
};

bool gesturing(WordClass c) { return c != WordClass::Function && c != WordClass::Content; }

}  // namespace

const std::map<std::string, std::string>& gesture_word_synonyms() { return kSynonyms; }

SyntheticSentence with_synonyms(SyntheticSentence sentence) {
  for (SyntheticWord& word : sentence.words) {
    if (!gesturing(word.word_class)) continue;
    const auto it = kSynonyms.find(word.text);
    if (it != kSynonyms.end()) word.text = it->second;
  }
  return sentence;
}

std::set<std::string> corpus_vocabulary() {
  std::set<std::string> words;
  for (const auto* list : {&kNouns, &kVerbs, &kAdjectives, &kBig, &kSmall, &kDeixis, &kEmphasis, &kQuestion, &kOrdinals})
    words.insert(list->begin(), list->end());
  for (const auto& [word, word_class] : literal_classes()) words.insert(word);
  for (const std::string& t : kTemplates) {
    std::istringstream slots(t);
    for (std::string slot; slots >> slot;) {
      if (slot.size() <= 2 && std::isupper(static_cast<unsigned char>(slot[0])) && slot != "I") continue;  // a slot
      for (char& c : slot) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      words.insert(slot);
    }
  }
  return words;
}

const char* word_class_name(WordClass word_class) {
  static const char* names[kWordClassCount] = {"function", "content", "self", "addressee", "deixis", "size_big",
                                               "size_small", "negation", "enumeration", "emphasis", "question"};
  return names[static_cast<int>(word_class)];
}

std::string SyntheticSentence::text() const {
  std::string out;
  for (size_t i = 0; i < words.size(); ++i) {
    std::string w = words[i].text;
    if (i == 0 || w == "i") w[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(w[0])));
    out += (i ? " " : "") + w;
  }
  return out + (question ? "?" : ".");
}

SyntheticSentence generate_sentence(SyntheticRandom& random) {
  SyntheticSentence sentence;
  std::istringstream slots(random.pick(kTemplates));
  for (std::string slot; slots >> slot;) add_slot(slot, random, sentence);
  return sentence;
}

}  // namespace gesturegen
