#include <placewise/language/lexicon.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::language {

// Embedded at build time (see language/CMakeLists.txt).
extern const std::string_view kLexiconJson;
extern const std::string_view kWordnetLexiconJson;

namespace {

using nlohmann::json;

std::vector<std::string> Split(std::string_view phrase) { return Words(phrase); }

std::string Lower(std::string_view text) { return JoinedWords(text); }

bool Matches(const Tokens& tokens, std::size_t pos, const std::vector<std::string>& words) {
  if (pos + words.size() > tokens.size()) return false;
  for (std::size_t k = 0; k < words.size(); ++k) {
    if (tokens[pos + k].separator || tokens[pos + k].text != words[k]) return false;
  }
  return true;
}

std::optional<Action> ActionNamed(const std::string& name) {
  static const std::map<std::string, Action, std::less<>> actions = {
      {"pick", Action::kPick},       {"place", Action::kPlace},
      {"give", Action::kGive},       {"release", Action::kRelease},
      {"return", Action::kReturn},   {"swap", Action::kSwap},
      {"gather", Action::kGather},   {"fill", Action::kFill},
      {"empty", Action::kEmpty},     {"clear", Action::kClear},
      {"arrange", Action::kArrange}, {"stack", Action::kStack},
      {"make", Action::kMake},       {"show", Action::kShow},
      {"unsupported", Action::kUnsupported}, {"unsafe", Action::kUnsafe}};
  const auto it = actions.find(name);
  if (it == actions.end()) return std::nullopt;
  return it->second;
}

// Candidate base forms of an inflected word: "placing" → place, "dropped" → drop, "carries" →
// carry.
std::vector<std::string> BaseForms(const std::string& w) {
  std::vector<std::string> out = {w};
  auto ends = [&](std::string_view suffix) {
    return w.size() > suffix.size() + 1 &&
           w.compare(w.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  auto stem = [&](std::size_t cut) { return w.substr(0, w.size() - cut); };
  if (ends("ing")) {
    const std::string s = stem(3);
    out.push_back(s);
    out.push_back(s + "e");
    if (s.size() >= 2 && s[s.size() - 1] == s[s.size() - 2]) out.push_back(s.substr(0, s.size() - 1));
  }
  if (ends("ed")) {
    const std::string s = stem(2);
    out.push_back(s);
    out.push_back(stem(1));
    if (s.size() >= 2 && s[s.size() - 1] == s[s.size() - 2]) out.push_back(s.substr(0, s.size() - 1));
    if (ends("ied")) out.push_back(stem(3) + "y");
  }
  if (ends("ies")) out.push_back(stem(3) + "y");
  if (ends("es")) out.push_back(stem(2));
  if (ends("s") && !ends("ss")) out.push_back(stem(1));
  return out;
}

}  // namespace

const char* ActionName(Action action) {
  switch (action) {
    case Action::kPick:
      return "pick";
    case Action::kPlace:
      return "place";
    case Action::kGive:
      return "give";
    case Action::kRelease:
      return "release";
    case Action::kReturn:
      return "return";
    case Action::kSwap:
      return "swap";
    case Action::kGather:
      return "gather";
    case Action::kFill:
      return "fill";
    case Action::kEmpty:
      return "empty";
    case Action::kClear:
      return "clear";
    case Action::kArrange:
      return "arrange";
    case Action::kStack:
      return "stack";
    case Action::kMake:
      return "make";
    case Action::kShow:
      return "show";
    case Action::kUnsupported:
      return "unsupported";
    case Action::kUnsafe:
      return "unsafe";
  }
  return "?";
}

void PhraseSet::Add(std::string_view phrase) {
  std::vector<std::string> words = Split(phrase);
  if (words.empty()) return;
  auto insert = [&](std::vector<std::vector<std::string>>& list) {
    if (std::find(list.begin(), list.end(), words) != list.end()) return;
    list.push_back(words);
    std::stable_sort(list.begin(), list.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
  };
  insert(by_first_[words.front()]);
  insert(by_last_[words.back()]);
}

std::optional<std::size_t> PhraseSet::LongestAt(const Tokens& tokens, std::size_t pos) const {
  if (pos >= tokens.size() || tokens[pos].separator) return std::nullopt;
  const auto it = by_first_.find(tokens[pos].text);
  if (it == by_first_.end()) return std::nullopt;
  for (const std::vector<std::string>& words : it->second) {
    if (Matches(tokens, pos, words)) return pos + words.size();
  }
  return std::nullopt;
}

std::optional<std::size_t> PhraseSet::LongestEndingAt(const Tokens& tokens, std::size_t begin,
                                                      std::size_t end) const {
  if (end == 0 || end > tokens.size() || end <= begin || tokens[end - 1].separator)
    return std::nullopt;
  const auto it = by_last_.find(tokens[end - 1].text);
  if (it == by_last_.end()) return std::nullopt;
  for (const std::vector<std::string>& words : it->second) {
    if (words.size() > end - begin) continue;
    if (Matches(tokens, end - words.size(), words)) return end - words.size();
  }
  return std::nullopt;
}

bool PhraseSet::Contains(std::string_view phrase) const {
  // Most phrases asked about start with a word that starts none of the set's.
  if (IsPlainWords(phrase) && by_first_.find(phrase.substr(0, phrase.find(' '))) == by_first_.end())
    return false;
  const std::vector<std::string> words = Split(phrase);
  if (words.empty()) return false;
  const auto it = by_first_.find(words.front());
  return it != by_first_.end() &&
         std::find(it->second.begin(), it->second.end(), words) != it->second.end();
}

std::string Singular(std::string_view word) {
  // Every rule below, and every exception but "jello", ends in "s": nothing else changes.
  if (word.empty() || word.back() != 's') return std::string(word);
  std::string w(word);
  auto ends = [&](std::string_view suffix) {
    return w.size() > suffix.size() + 1 &&
           w.compare(w.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (w == "scissors" || w == "glass" || w == "citrus" || w == "grass" || w == "chips" ||
      w == "crackers" || w == "jello" || w == "this" || w == "has" || w == "is" || w == "its" ||
      w == "was" || w == "us" || w == "yes")
    return w;
  if (ends("ies")) return w.substr(0, w.size() - 3) + "y";
  if (ends("ches") || ends("shes") || ends("xes") || ends("sses")) return w.substr(0, w.size() - 2);
  if (ends("s") && !ends("ss") && !ends("us")) return w.substr(0, w.size() - 1);
  return w;
}

const Lexicon& Lexicon::Builtin() {
  static const Lexicon lexicon(kLexiconJson, kWordnetLexiconJson, scene::Catalog::Builtin());
  return lexicon;
}

Lexicon::Lexicon(std::string_view lexicon_json, std::string_view wordnet_json,
                 const scene::Catalog& catalog)
    : catalog_(&catalog), serial_([] {
        static std::atomic<std::uint64_t> next{1};
        return next++;
      }()) {
  json hand;
  json wordnet;
  try {
    hand = json::parse(lexicon_json);
    wordnet = json::parse(wordnet_json);
  } catch (const json::exception& e) {
    throw scene::InputError("lexicon", std::string("malformed JSON: ") + e.what());
  }
  try {
    // Verbs: WordNet's first, the hand list over them (it knows the senses that matter here).
    for (const auto& [lemma, entry] : wordnet.at("verbs").items()) {
      const auto action = ActionNamed(entry.at("action").get<std::string>());
      if (!action) throw scene::InputError("lexicon.verbs", "unknown action for " + lemma);
      actions_[lemma] = *action;
      senses_[lemma] = entry.at("sense").get<std::string>();
    }
    wordnet_verbs_ = actions_.size();
    for (const auto& [lemma, name] : hand.at("verbs").items()) {
      const auto action = ActionNamed(name.get<std::string>());
      if (!action) {
        throw scene::InputError("lexicon.verbs." + lemma,
                                "unknown action '" + name.get<std::string>() + "'");
      }
      // The hand list decides; a WordNet sense that agrees stays as the word's source.
      if (const auto it = actions_.find(lemma); it != actions_.end() && it->second != *action)
        senses_.erase(lemma);
      actions_[lemma] = *action;
    }
    for (const auto& [form, base] : wordnet.at("verb_forms").items())
      verb_forms_[form] = base.get<std::string>();
    for (const auto& [lemma, action] : actions_) {
      const std::vector<std::string> words = Split(lemma);
      if (words.size() > 1) multiword_verbs_.push_back(words);
    }
    std::stable_sort(multiword_verbs_.begin(), multiword_verbs_.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
    for (const json& noun : wordnet.at("nouns")) thing_nouns_.push_back(noun.get<std::string>());
    for (const auto& [noun, others] : wordnet.at("noun_synonyms").items())
      noun_synonyms_[noun] = others.get<std::vector<std::string>>();
    for (const auto& [compound, head] : wordnet.at("compound_heads").items())
      compound_heads_[compound] = head.get<std::string>();
    std::sort(thing_nouns_.begin(), thing_nouns_.end());

    // Names of the catalog's classes, with the lexicon's synonyms.
    const json& classes = hand.at("classes");
    for (const scene::CatalogEntry& entry : catalog.entries()) {
      auto add = [&](const std::string& name) {
        auto& ids = names_[Lower(name)];
        if (std::find(ids.begin(), ids.end(), entry.class_id) == ids.end())
          ids.push_back(entry.class_id);
        AddKnown(name);
      };
      add(entry.class_id);
      add(entry.name);
      std::vector<std::string>& synonyms = synonyms_[entry.class_id];
      if (classes.contains(entry.class_id)) {
        for (const json& s : classes.at(entry.class_id)) {
          synonyms.push_back(s.get<std::string>());
          add(synonyms.back());
        }
      }
    }
    for (const auto& [category, phrases] : hand.at("categories").items()) {
      category_names_[Lower(category)] = category;
      AddKnown(category);
      for (const json& phrase : phrases) {
        category_names_[Lower(phrase.get<std::string>())] = category;
        AddKnown(phrase.get<std::string>());
      }
    }
    auto words_in = [](const std::string& phrase) {
      return static_cast<std::size_t>(std::count(phrase.begin(), phrase.end(), ' ')) + 1;
    };
    for (const auto& [name, ids] : names_)
      longest_name_words_ = std::max(longest_name_words_, words_in(name));
    for (const auto& [phrase, category] : category_names_)
      longest_name_words_ = std::max(longest_name_words_, words_in(phrase));
    auto add_name_words = [&](const std::string& phrase) {
      for (std::size_t b = 0; b <= phrase.size();) {
        const std::size_t space = std::min(phrase.find(' ', b), phrase.size());
        name_words_.insert(phrase.substr(b, space - b));
        b = space + 1;
      }
    };
    for (const auto& [name, ids] : names_) add_name_words(name);
    for (const auto& [phrase, category] : category_names_) add_name_words(phrase);
    for (const std::string& color : catalog.color_names()) {
      colors_[color] = color;
      AddKnown(color);
    }
    for (const auto& [word, color] : hand.at("colors").items()) {
      colors_[word] = color.get<std::string>();
      AddKnown(word);
    }
    for (const auto& [word, color] : hand.at("color_adjectives").items()) {
      colors_[word] = color.get<std::string>();
      AddKnown(word);
    }
    for (const json& noun : hand.at("mass_nouns")) mass_nouns_.push_back(noun.get<std::string>());
    for (const json& noun : hand.at("count_or_mass"))
      count_or_mass_.push_back(noun.get<std::string>());
    const auto map_of = [&](const char* key, std::map<std::string, std::string, std::less<>>& out,
                            PhraseSet* set) {
      for (const auto& [word, value] : hand.at(key).items()) {
        out[Lower(word)] = value.get<std::string>();
        if (set) set->Add(word);
        AddKnown(word);
      }
    };
    map_of("generic_nouns", generic_, nullptr);
    map_of("sizes", sizes_, nullptr);
    map_of("pronouns", pronouns_, &pronoun_set_);
    map_of("requests", request_kinds_, &requests_);
    map_of("relative_directions", relative_, &relative_set_);
    for (const auto& [word, n] : hand.at("ordinals").items()) {
      ordinals_[word] = n.get<int>();
      AddKnown(word);
    }
    for (const auto& [phrase, metres] : hand.at("quantities").items()) {
      quantities_[Lower(phrase)] = metres.get<double>();
      quantity_set_.Add(phrase);
      AddKnown(phrase);
    }
    const auto list_of = [&](const char* key, PhraseSet& set) {
      for (const json& phrase : hand.at(key)) {
        set.Add(phrase.get<std::string>());
        AddKnown(phrase.get<std::string>());
      }
    };
    list_of("politeness", politeness_);
    list_of("closers", closers_);
    list_of("tag_questions", tag_questions_);
    list_of("vocatives", vocatives_);
    list_of("pointing", pointing_);
    list_of("elsewhere", elsewhere_);
    list_of("with_words", with_words_);
    list_of("together", together_);
    for (const auto& [phrase, kinds] : hand.at("needs").items()) {
      std::vector<std::string>& out = needs_[Lower(phrase)];
      for (const json& kind : kinds) out.push_back(kind.get<std::string>());
      need_set_.Add(phrase);
      AddKnown(phrase);
    }
    if (hand.contains("hazards")) {
      for (const json& h : hand.at("hazards")) {
        Hazard hazard;
        hazard.object = h.at("object").get<std::string>();
        hazard.into = h.at("into").get<std::vector<std::string>>();
        hazard.why = h.at("why").get<std::string>();
        hazards_.push_back(std::move(hazard));
      }
    }
    list_of("fillers", fillers_);
    list_of("keep_others", keep_others_);
    list_of("here_words", here_);
    list_of("exceptions", exceptions_);
    list_of("off_table", off_table_);
    list_of("fixtures", fixtures_);
    list_of("particles", particles_);
    list_of("not_verbs", not_verbs_);
    list_of("negations", not_verbs_);  // "not" is no verb either
    for (const auto& [lemma, action] : actions_) AddKnown(lemma);
  } catch (const json::exception& e) {
    throw scene::InputError("lexicon", std::string("unexpected structure: ") + e.what());
  }
  // The function words of the grammars.
  for (const char* word :
       {"the", "a", "an", "of", "to", "on", "in", "at", "by", "with", "from", "into", "onto",
        "and", "or", "but", "then", "first", "next", "after", "before", "that", "which", "is",
        "are", "be", "me", "my", "your", "you", "i", "we", "us", "it", "them", "this", "these",
        "those", "there", "here", "where", "what", "all", "every", "each", "both", "other",
        "others", "some", "any", "one", "ones", "left", "right", "front", "back", "behind",
        "middle", "centre", "center", "side", "corner", "near", "far", "close", "closer",
        "closest", "nearest", "farthest", "furthest", "top", "inside", "between", "next",
        "beside", "away", "up", "down", "over", "out", "off", "so", "as", "than", "same",
        "similar", "colour", "color", "shape", "size", "kind", "type", "like", "too", "also",
        "not", "no", "do", "don't", "please", "now", "again", "leftmost", "rightmost", "table",
        "cm", "m", "mm", "centimetres", "centimeters", "inches", "where", "was", "were", "had",
        "used", "its", "their", "own", "frame", "view", "point", "towards", "toward", "against",
        "around", "together", "apart", "row", "line", "circle", "edge", "end", "half", "let",
        "us", "can", "could", "would", "will", "should", "must", "have", "has", "want", "need",
        "like", "mind", "would"}) {
    AddKnown(word);
  }
  std::sort(known_.begin(), known_.end());
  known_.erase(std::unique(known_.begin(), known_.end()), known_.end());
}

void Lexicon::AddKnown(std::string_view phrase) {
  for (const std::string& w : Split(phrase)) known_.push_back(w);
}

std::optional<Action> Lexicon::ActionOf(std::string_view lemma) const {
  const auto it = actions_.find(lemma);
  if (it == actions_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> Lexicon::VerbLemma(std::string_view word) const {
  const std::string w(word);
  if (actions_.count(w)) return w;
  if (const auto it = verb_forms_.find(w); it != verb_forms_.end()) return it->second;
  for (const std::string& base : BaseForms(w)) {
    if (actions_.count(base)) return base;
  }
  return std::nullopt;
}

std::optional<VerbMatch> Lexicon::VerbAt(const Tokens& tokens, std::size_t pos) const {
  if (pos >= tokens.size() || tokens[pos].separator) return std::nullopt;
  const auto lemma_of_first = VerbLemma(tokens[pos].text);
  // Multi-word verbs ("let go of", "pick up", "put back"), the first word inflected or not.
  for (const std::vector<std::string>& words : multiword_verbs_) {
    if (pos + words.size() > tokens.size()) continue;
    const bool first = tokens[pos].text == words.front() ||
                       (lemma_of_first && *lemma_of_first == words.front());
    if (!first) continue;
    bool rest = true;
    for (std::size_t k = 1; k < words.size() && rest; ++k)
      rest = !tokens[pos + k].separator && tokens[pos + k].text == words[k];
    if (!rest) continue;
    std::string lemma;
    for (const std::string& w : words) AppendWord(lemma, w);
    VerbMatch match;
    match.action = actions_.at(lemma);
    match.lemma = lemma;
    match.end = pos + words.size();
    if (const auto s = senses_.find(lemma); s != senses_.end()) match.sense = s->second;
    return match;
  }
  // "can", "let", "like": words that look like verbs but do not start a command here.
  if (!lemma_of_first || not_verbs_.LongestAt(tokens, pos)) return std::nullopt;
  VerbMatch match;
  match.action = actions_.at(*lemma_of_first);
  match.lemma = *lemma_of_first;
  match.end = pos + 1;
  if (const auto s = senses_.find(*lemma_of_first); s != senses_.end()) match.sense = s->second;
  return match;
}

std::vector<std::string> Lexicon::ClassesNamed(std::string_view name, bool* plural) const {
  const std::string lower = Lower(name);
  if (plural) *plural = false;
  if (auto it = names_.find(lower); it != names_.end()) return it->second;
  if (plural) *plural = true;
  // Plural of a single- or multi-word name: make the last word singular.
  const std::size_t space = lower.rfind(' ');
  const std::string head = space == std::string::npos ? "" : lower.substr(0, space + 1);
  const std::string last = space == std::string::npos ? lower : lower.substr(space + 1);
  if (auto it = names_.find(head + Singular(last)); it != names_.end()) return it->second;
  return {};
}

std::optional<std::string> Lexicon::CategoryNamed(std::string_view phrase) const {
  const std::string lower = Lower(phrase);
  if (auto it = category_names_.find(lower); it != category_names_.end()) return it->second;
  return std::nullopt;
}

std::optional<std::string> Lexicon::ColorNamed(std::string_view word) const {
  const std::string lower = Lower(word);
  if (auto it = colors_.find(lower); it != colors_.end()) return it->second;
  return std::nullopt;
}

const std::vector<std::string>& Lexicon::SynonymsOf(std::string_view class_id) const {
  static const std::vector<std::string> kNone;
  const auto it = synonyms_.find(class_id);
  return it == synonyms_.end() ? kNone : it->second;
}

std::vector<std::string> Lexicon::AllNames() const {
  std::vector<std::string> out;
  for (const auto& [name, classes] : names_) out.push_back(name);
  for (const auto& [phrase, category] : category_names_) out.push_back(phrase);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const std::vector<std::string>& Lexicon::NeedOf(std::string_view phrase) const {
  static const std::vector<std::string> kNone;
  const auto it = needs_.find(Lower(phrase));
  return it == needs_.end() ? kNone : it->second;
}

bool Lexicon::IsMassNoun(std::string_view phrase) const {
  return std::find(mass_nouns_.begin(), mass_nouns_.end(), Lower(phrase)) != mass_nouns_.end();
}

bool Lexicon::IsCountOrMass(std::string_view phrase) const {
  return std::find(count_or_mass_.begin(), count_or_mass_.end(), Lower(phrase)) !=
         count_or_mass_.end();
}

bool Lexicon::IsThingNoun(std::string_view word) const {
  const std::string w(word);
  auto known = [&](const std::string& n) {
    return std::binary_search(thing_nouns_.begin(), thing_nouns_.end(), n);
  };
  if (known(w) || known(Singular(w))) return true;
  // "knives", "tomatoes", "dishes" beside what Singular does.
  auto ends = [&](std::string_view suffix) {
    return w.size() > suffix.size() + 1 &&
           w.compare(w.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends("ves")) {
    const std::string stem = w.substr(0, w.size() - 3);
    if (known(stem + "f") || known(stem + "fe")) return true;
  }
  if (ends("es") && known(w.substr(0, w.size() - 2))) return true;
  return false;
}

std::optional<std::string> Lexicon::GenericNoun(std::string_view word) const {
  const auto it = generic_.find(word);
  if (it == generic_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> Lexicon::SizeWord(std::string_view word) const {
  const auto it = sizes_.find(word);
  if (it == sizes_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> Lexicon::Ordinal(std::string_view word) const {
  const auto it = ordinals_.find(word);
  if (it == ordinals_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> Lexicon::PronounKind(std::string_view phrase) const {
  const auto it = pronouns_.find(Lower(phrase));
  if (it == pronouns_.end()) return std::nullopt;
  return it->second;
}

std::string Lexicon::RequestKind(std::string_view phrase) const {
  const auto it = request_kinds_.find(Lower(phrase));
  return it == request_kinds_.end() ? "" : it->second;
}

std::optional<double> Lexicon::QuantityOf(std::string_view phrase) const {
  const auto it = quantities_.find(Lower(phrase));
  if (it == quantities_.end()) return std::nullopt;
  return it->second;
}

std::optional<std::string> Lexicon::RelativeDirectionOf(std::string_view phrase) const {
  const auto it = relative_.find(Lower(phrase));
  if (it == relative_.end()) return std::nullopt;
  return it->second;
}

const std::vector<std::string>& Lexicon::NounSynonyms(std::string_view noun) const {
  static const std::vector<std::string> kNone;
  const auto it = noun_synonyms_.find(noun);
  return it == noun_synonyms_.end() ? kNone : it->second;
}

std::optional<std::string> Lexicon::CompoundHead(std::string_view noun) const {
  const auto it = compound_heads_.find(noun);
  if (it == compound_heads_.end()) return std::nullopt;
  return it->second;
}

bool Lexicon::IsGrammarWord(std::string_view word) const {
  const std::string w(word);
  return std::binary_search(known_.begin(), known_.end(), w) ||
         std::binary_search(known_.begin(), known_.end(), Singular(w));
}

bool Lexicon::Knows(std::string_view word) const {
  const std::string w(word);
  if (IsNumber(w) || NumberWord(w) || IsUnitWord(w)) return true;
  if (std::binary_search(known_.begin(), known_.end(), w)) return true;
  if (std::binary_search(known_.begin(), known_.end(), Singular(w))) return true;
  if (VerbLemma(w)) return true;
  return IsThingNoun(w);
}

namespace {

std::array<std::uint8_t, 27> LetterCounts(std::string_view word) {
  std::array<std::uint8_t, 27> counts{};
  for (const char c : word) {
    std::uint8_t& slot = counts[c >= 'a' && c <= 'z' ? c - 'a' : 26];
    if (slot < 255) ++slot;
  }
  return counts;
}

// A lower bound of TypoDistance: an edit changes one letter count by one (a swap none), so words
// whose counts differ by more than `allowed` letters are further apart than that.
bool CountsWithin(const std::array<std::uint8_t, 27>& a, const std::array<std::uint8_t, 27>& b,
                  int allowed) {
  int more = 0, fewer = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const int d = static_cast<int>(a[i]) - static_cast<int>(b[i]);
    if (d > 0) more += d;
    if (d < 0) fewer -= d;
    if (more > allowed || fewer > allowed) return false;
  }
  return true;
}

// Answers kept per lexicon; a bound, so that a stream of new words (a fuzzer, a long session)
// does not grow it without end.
constexpr std::size_t kMaxCachedCorrections = 20000;

}  // namespace

std::optional<std::string> Lexicon::Correction(std::string_view word) const {
  {
    std::lock_guard<std::mutex> lock(corrections_->mutex);
    if (const auto it = corrections_->answers.find(word); it != corrections_->answers.end())
      return it->second;
  }
  std::optional<std::string> answer = CorrectionAnew(word);
  std::lock_guard<std::mutex> lock(corrections_->mutex);
  if (corrections_->answers.size() >= kMaxCachedCorrections) corrections_->answers.clear();
  corrections_->answers.emplace(std::string(word), answer);
  return answer;
}

std::optional<std::string> Lexicon::CorrectionAnew(std::string_view word) const {
  if (word.size() < 2 || Knows(word)) return std::nullopt;
  if (!std::all_of(word.begin(), word.end(), [](char c) { return c >= 'a' && c <= 'z'; }))
    return std::nullopt;
  CorrectionCache& cache = *corrections_;
  std::call_once(cache.indexed, [&] {
    std::vector<std::string> words = known_;
    for (const auto& [form, lemma] : verb_forms_) words.push_back(form);
    for (const auto& [lemma, action] : actions_) {
      if (lemma.find(' ') == std::string::npos) words.push_back(lemma);
    }
    std::sort(words.begin(), words.end());
    words.erase(std::unique(words.begin(), words.end()), words.end());
    for (std::string& w : words) {
      if (w.size() < 2) continue;
      if (cache.by_length.size() <= w.size()) cache.by_length.resize(w.size() + 1);
      const auto letters = LetterCounts(w);
      cache.by_length[w.size()].push_back({std::move(w), letters});
    }
  });
  // The one known word nearest within the edits allowed; none when two are as near.
  const int allowed = word.size() <= 5 ? 1 : 2;
  const auto letters = LetterCounts(word);
  const std::string* best = nullptr;
  int best_distance = allowed + 1;
  bool tie = false;
  const std::size_t shortest =
      word.size() > 2 ? std::max<std::size_t>(3, word.size() - allowed) : 2;
  const std::size_t longest = word.size() == 2 ? 2 : word.size() + allowed;
  for (std::size_t length = shortest; length <= longest && length < cache.by_length.size();
       ++length) {
    for (const CorrectionCache::Candidate& candidate : cache.by_length[length]) {
      // Two letters: only a swap ("ot" → "to").
      if (word.size() == 2 && (candidate.word[0] != word[1] || candidate.word[1] != word[0]))
        continue;
      if (!CountsWithin(letters, candidate.letters, allowed)) continue;
      const int d = TypoDistance(word, candidate.word);
      if (d < best_distance) {
        best = &candidate.word;
        best_distance = d;
        tie = false;
      } else if (d == best_distance) {
        tie = true;
      }
    }
  }
  if (!best || tie) return std::nullopt;
  return *best;
}

}  // namespace placewise::language
