// The vocabulary: what the words of a tabletop command mean, as data. Compiled in from
// language/data/lexicon.json (verbs and the actions they take, politeness, fillers, quantities,
// colours, sizes, synonyms of the catalog's classes and categories) and from WordNet at build
// time (language/tools/wordnet_lexicon.cc: the put / move / take / give senses and their
// troponyms, the senses of throwing, pouring, cutting and breaking, and the nouns of things).
//
//   const Lexicon& lexicon = Lexicon::Builtin();
//   std::optional<VerbMatch> verb = lexicon.VerbAt(tokens, 0);   // "plonk" → Action::kPlace
//   lexicon.ClassesNamed("spam");                                 // {"010_potted_meat_can"}
//   lexicon.Politeness().LongestAt(tokens, 0);                    // "could you please" → 3
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/language/text.h>
#include <placewise/scene/catalog.h>

namespace placewise::language {

// What a verb asks for.
enum class Action {
  kPick,         // take into the hand
  kPlace,        // to a destination, or somewhere else
  kGive,         // to the user, unless a destination is said
  kRelease,      // put down what is held
  kReturn,       // back where it was
  kSwap,         // two objects exchange places
  kGather,       // bring objects together
  kFill,         // put objects into a container
  kEmpty,        // take everything out of a container
  kClear,        // clear (a part of) the table
  kArrange,      // arrange objects (a task, or a place)
  kStack,        // one on another
  kMake,         // a task: "make a bowl of fruits"
  kShow,         // say where something is
  kUnsupported,  // not something the robot does (throw, pour, cut)
  kUnsafe,       // it would damage something (smash, crush)
};
const char* ActionName(Action action);  // "place"

struct VerbMatch {
  Action action = Action::kPlace;
  std::string lemma;       // "pick up", "plonk"
  std::size_t end = 0;     // token after the verb (and its particle)
  std::string sense;       // the WordNet sense it came from ("put.v.01"), "" for the hand list
};

// Phrases of one or more words, matched at a token position, longest first.
class PhraseSet {
 public:
  void Add(std::string_view phrase);
  // The end of the longest phrase starting at `pos`, or nothing.
  std::optional<std::size_t> LongestAt(const Tokens& tokens, std::size_t pos) const;
  // The start of the longest phrase ending at `end` (after `begin`), or nothing.
  std::optional<std::size_t> LongestEndingAt(const Tokens& tokens, std::size_t begin,
                                             std::size_t end) const;
  bool Contains(std::string_view phrase) const;

 private:
  std::map<std::string, std::vector<std::vector<std::string>>, std::less<>> by_first_;
  std::map<std::string, std::vector<std::vector<std::string>>, std::less<>> by_last_;
};

class Lexicon {
 public:
  // The vocabulary compiled into the binary, over the built-in catalog.
  static const Lexicon& Builtin();
  // From the two documents (the hand lexicon and the WordNet part) over `catalog`; throws
  // scene::InputError on a malformed document.
  Lexicon(std::string_view lexicon_json, std::string_view wordnet_json,
          const scene::Catalog& catalog);

  const scene::Catalog& catalog() const { return *catalog_; }

  // Verbs: the longest verb at `pos` in any inflection ("placing", "threw", "picks up").
  std::optional<VerbMatch> VerbAt(const Tokens& tokens, std::size_t pos) const;
  // The action of a verb lemma, if the lexicon knows it.
  std::optional<Action> ActionOf(std::string_view lemma) const;
  // The base form of an inflected verb the lexicon knows ("threw" → "throw", "putting" → "put").
  std::optional<std::string> VerbLemma(std::string_view word) const;
  std::size_t verb_count() const { return actions_.size(); }
  std::size_t wordnet_verb_count() const { return wordnet_verbs_; }

  // Names: classes by name or synonym (singular or plural), categories by phrase, colours.
  std::vector<std::string> ClassesNamed(std::string_view name, bool* plural = nullptr) const;
  std::optional<std::string> CategoryNamed(std::string_view phrase) const;
  std::optional<std::string> ColorNamed(std::string_view word) const;
  const std::vector<std::string>& SynonymsOf(std::string_view class_id) const;
  // Every name the lexicon knows: class names, synonyms, category phrases.
  std::vector<std::string> AllNames() const;
  // The most words any of them has ("tomato soup can": 3): no longer span of a phrase names one.
  std::size_t LongestNameWords() const { return longest_name_words_; }
  // A number no other lexicon of the process has (a copy keeps it: a lexicon never changes once
  // made): what callers keep of a lexicon's answers is kept under it.
  std::uint64_t serial() const { return serial_; }
  // Whether a word (lower case) is one of the words of those names ("soup" of "tomato soup can").
  bool IsNameWord(std::string_view word) const { return name_words_.count(word) > 0; }
  bool IsMassNoun(std::string_view phrase) const;
  // A noun that is a mass noun or a count noun ("fruit"): "the fruit" with several on the table
  // may mean all of them or one, so a command asks which.
  bool IsCountOrMass(std::string_view phrase) const;
  // A noun that names a thing one could have on a table (WordNet's artifacts and foods), in the
  // singular or the plural: "knife", "forks".
  bool IsThingNoun(std::string_view word) const;
  // WordNet's other nouns of one word for the same thing ("cube" → "block"); empty if none.
  const std::vector<std::string>& NounSynonyms(std::string_view noun) const;
  // The noun a closed compound is a kind of, from WordNet ("toolbox" → "box"); none for
  // "pineapple", which is no apple.
  std::optional<std::string> CompoundHead(std::string_view noun) const;
  // "object", "thing", "stuff": "one", "many" or "all"; nothing for other words.
  std::optional<std::string> GenericNoun(std::string_view word) const;
  // "biggest" → "largest", "tiny" → "smallest"; "tallest", "shortest".
  std::optional<std::string> SizeWord(std::string_view word) const;
  // "second" → 2, "last" → -1.
  std::optional<int> Ordinal(std::string_view word) const;
  // "it" → "one", "them" → "many", "the other one" → "other", "the rest" → "others".
  std::optional<std::string> PronounKind(std::string_view phrase) const;

  // Phrase sets.
  const PhraseSet& Politeness() const { return politeness_; }
  const PhraseSet& Closers() const { return closers_; }
  // ", right?", ", ok?": a question tag after a comma at the end of a sentence.
  const PhraseSet& TagQuestions() const { return tag_questions_; }
  // Who is addressed ("robot", "buddy"), after a comma at the end: ", robot".
  const PhraseSet& Vocatives() const { return vocatives_; }
  // "see the plum?", "there's a mug": a sentence that points at something, no command.
  const PhraseSet& Pointing() const { return pointing_; }
  // "somewhere else", "out of the way": a place away from where the object is.
  const PhraseSet& Elsewhere() const { return elsewhere_; }
  // "with", "together with", "among": where the objects named are.
  const PhraseSet& WithWords() const { return with_words_; }
  // "together", "next to each other", "in one place": the objects named, next to one another.
  const PhraseSet& Together() const { return together_; }
  // "thirsty", "something to eat": what a person needs, as the categories or tags of the objects
  // that meet it ("drink"; "fruit", "snack"); empty for other phrases.
  const PhraseSet& Needs() const { return need_set_; }
  const std::vector<std::string>& NeedOf(std::string_view phrase) const;
  // What must never go in or on what: an object of category `object` inside or on top of one of
  // a category in `into` is refused as unsafe, saying `why`.
  struct Hazard {
    std::string object;
    std::vector<std::string> into;
    std::string why;
  };
  const std::vector<Hazard>& Hazards() const { return hazards_; }
  const PhraseSet& Fillers() const { return fillers_; }
  const PhraseSet& KeepOthers() const { return keep_others_; }
  const PhraseSet& HereWords() const { return here_; }
  const PhraseSet& Exceptions() const { return exceptions_; }
  const PhraseSet& Pronouns() const { return pronoun_set_; }
  const PhraseSet& OffTable() const { return off_table_; }
  const PhraseSet& Fixtures() const { return fixtures_; }
  const PhraseSet& Particles() const { return particles_; }
  const PhraseSet& NotVerbs() const { return not_verbs_; }
  // "i would like" → "want", "can i have" → "give".
  const PhraseSet& Requests() const { return requests_; }
  std::string RequestKind(std::string_view phrase) const;
  // "a little" → 0.05 (metres), "a lot" → 0.2.
  const PhraseSet& QuantityPhrases() const { return quantity_set_; }
  std::optional<double> QuantityOf(std::string_view phrase) const;
  // "further back" → "back", "closer to me" → "user".
  const PhraseSet& RelativeDirections() const { return relative_set_; }
  std::optional<std::string> RelativeDirectionOf(std::string_view phrase) const;

  // Whether a word means anything to the lexicon (a verb, a name, a function word of the
  // grammar, a thing noun): words that are none of these are typos or extras.
  bool Knows(std::string_view word) const;
  // A word of the lexicon's own phrases (verbs, places, fillers, names), not only of WordNet.
  bool IsGrammarWord(std::string_view word) const;
  // The known word a word it does not know most likely misspells ("mvoe" → "move", "nxet" →
  // "next", "giv" → "give"): one edit for words of up to 5 letters (a swap only for 2), two
  // beyond, and only when no other word is as near.
  std::optional<std::string> Correction(std::string_view word) const;

 private:
  void AddKnown(std::string_view phrase);

  const scene::Catalog* catalog_;
  std::uint64_t serial_;
  std::map<std::string, Action, std::less<>> actions_;
  std::map<std::string, std::string, std::less<>> senses_;
  std::map<std::string, std::string, std::less<>> verb_forms_;
  std::size_t wordnet_verbs_ = 0;
  std::vector<std::vector<std::string>> multiword_verbs_;  // longest first
  std::map<std::string, std::vector<std::string>, std::less<>> names_;  // name → classes
  std::map<std::string, std::string, std::less<>> category_names_;      // phrase → category
  std::size_t longest_name_words_ = 1;
  std::set<std::string, std::less<>> name_words_;
  std::map<std::string, std::vector<std::string>, std::less<>> synonyms_;
  std::map<std::string, std::string, std::less<>> colors_;  // word → canonical
  std::map<std::string, std::string, std::less<>> generic_;
  std::map<std::string, std::string, std::less<>> sizes_;
  std::map<std::string, int, std::less<>> ordinals_;
  std::map<std::string, std::string, std::less<>> pronouns_;
  std::map<std::string, std::string, std::less<>> request_kinds_;
  std::map<std::string, double, std::less<>> quantities_;
  std::map<std::string, std::vector<std::string>, std::less<>> needs_;
  std::vector<Hazard> hazards_;
  std::map<std::string, std::string, std::less<>> relative_;
  std::vector<std::string> mass_nouns_;
  std::vector<std::string> count_or_mass_;
  std::vector<std::string> thing_nouns_;  // sorted
  std::vector<std::string> known_;        // every word of every phrase, sorted
  std::map<std::string, std::vector<std::string>, std::less<>> noun_synonyms_;
  std::map<std::string, std::string, std::less<>> compound_heads_;
  // Correction's answers, shared by copies and threads (the vocabulary never changes).
  struct CorrectionCache {
    std::mutex mutex;
    std::map<std::string, std::optional<std::string>, std::less<>> answers;
    // The words a typo may be, by length, each with its letter counts (built at the first
    // correction): a word is compared only with words it could be within the edits allowed.
    struct Candidate {
      std::string word;
      std::array<std::uint8_t, 27> letters;  // a–z, then every other byte
    };
    std::once_flag indexed;
    std::vector<std::vector<Candidate>> by_length;
  };
  std::shared_ptr<CorrectionCache> corrections_ = std::make_shared<CorrectionCache>();
  std::optional<std::string> CorrectionAnew(std::string_view word) const;
  PhraseSet pointing_, need_set_, elsewhere_, with_words_, together_;
  PhraseSet politeness_, closers_, tag_questions_, vocatives_, fillers_, keep_others_, here_, exceptions_, pronoun_set_,
      off_table_, fixtures_, particles_, not_verbs_, requests_, quantity_set_, relative_set_;
};

// Plural → singular for the common English patterns ("dishes", "berries", "boxes", "fruits";
// "scissors" stays).
std::string Singular(std::string_view word);

}  // namespace placewise::language
