#include <placewise/language/command.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <set>

#include <placewise/constraints/placement_problem.h>
#include <placewise/language/location.h>
#include <placewise/language/reference.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>
#include <placewise/scene/polygon.h>

#include "language/reading_scope.h"

// How a command is read.
//
// The text becomes tokens (text.h). Phrases that forbid touching anything else are taken out
// first and become a flag of every frame. Sentences, and within them clauses, are cut at strong
// separators ("then", "after that", "finally", ";") and at "and" / "," before a new verb; "but
// first X" moves X before the clause it follows. A clause loses its openers and closers
// (politeness, "okay", "thanks"), then is read as
//   - a request without a verb: "I'd like the mug on the plate" (place), "can I have the apple"
//     (give), "where is the apple" (show);
//   - a verb of the lexicon with its object and location: every split of the words after the verb
//     into an object phrase (Referents) and a location (the location grammar, or one of the forms
//     read here: "over here", "back where it was", "a bit to the left", "the same place"), the
//     shortest object first;
//   - a task of the library ("make a bowl of fruits"), when no verb reading has a place;
//   - without a verb, as the clause before it did ("pear to the plate, plum to the bowl", "then
//     the plum too").
// A verb that serves two halves ("the pear on the plate and the plum in the bowl") is tried at
// every "and" / ",". What cannot be read becomes a note, a question or a refusal, never an
// exception.
namespace placewise::language {
namespace {

using constraints::Constraint;
using constraints::Region;
using constraints::Relation;
using scene::Object;
using WordSet = std::set<std::string, std::less<>>;
using CFrame = language::Frame;

// How far relative motions go when the amount is not said, and how exactly.
constexpr double kDefaultShift = 0.10;
constexpr double kLeastTolerance = 0.02;
// "move the apple" with no place: somewhere at least this far from where it is.
constexpr double kElsewhere = 0.05;
// "back where it was": within this of its old place.
constexpr double kReturnTolerance = 0.03;
// How many places a reading of a command may try to split a clause into parts said one after
// another ("the apple in the bowl, the pear on the plate, and the plum by the mug" tries 3). Each
// split reads what follows it again, with the part before it remembered, so a clause of many
// commas (found by the fuzzer: 30 commas between stray words took 0.8 s) would be read in
// exponentially many ways; past this many, it is not understood.
constexpr int kMaxClauseSplits = 64;

const WordSet kStrongSeparators = {"then", "afterwards", "finally", "lastly", "next",
                                   "afterward", "subsequently"};
// Words that say how an object should go there, in the object's slot: "to be", "to go".
const WordSet kLinkWords = {"to", "be", "go", "goes", "sit", "sits", "stand", "stands", "placed",
                            "put", "moved", "sitting", "standing", "lying", "set", "kept",
                            "positioned", "located", "left"};

struct Span {
  std::size_t begin = 0;
  std::size_t end = 0;
  bool before_previous = false;  // "but first …": done before the clause it follows
  // "from where I'm standing, put …": whose left and right the sentence's places are in.
  std::string viewpoint;
  // After a colon: "get breakfast ready: apple and orange on the plate, …" says how.
  bool elaborates = false;
};

// What went wrong in a clause, most specific first.
struct Issue {
  enum class Kind { kNone, kUnknown, kQuestion, kRefusal };
  Kind kind = Kind::kNone;
  Refusal refusal = Refusal::kNone;
  std::string reason;
  Question question;
  std::size_t reach = 0;  // how far into the clause the reading got (the deepest is reported)

  int Rank() const {
    switch (kind) {
      case Kind::kNone:
        return 0;
      case Kind::kUnknown:
        return 1;
      case Kind::kQuestion:
        return 3;
      case Kind::kRefusal:
        return refusal == Refusal::kNotUnderstood ? 1 : 2;
    }
    return 0;
  }
};

struct ClauseResult {
  std::vector<CFrame> frames;
  Issue issue;
  bool prohibition = false;  // "don't put the apple in the bowl": what must not happen
  // "see the plum?", "the banana and the peach are lying around": objects pointed at, for the
  // clauses after to refer to; no action.
  std::vector<std::string> pointed;
  // With prohibition: the objects are where they must not be, so they move even if no other
  // clause says so ("the plum shouldn't be on the plate").
  bool must_leave = false;
  // A bare object phrase ("the apple that's closest to the mug, put it next to the lemon"): no
  // command alone, the topic of the clauses after it.
  std::vector<std::string> topic;
  bool ok() const { return issue.kind == Issue::Kind::kNone && !frames.empty(); }
};

// Sets a flag for a scope: the collective reading inside a task or a collective verb.
class Collectively {
 public:
  explicit Collectively(bool* flag) : flag_(flag), was_(*flag) { *flag_ = true; }
  ~Collectively() { *flag_ = was_; }
  Collectively(const Collectively&) = delete;
  Collectively& operator=(const Collectively&) = delete;

 private:
  bool* flag_;
  bool was_;
};

const Object* Find(const scene::Scene& scene, const std::string& id) {
  if (const Object* o = scene.Find(id)) return o;
  if (scene.held && scene.held->id == id) return &*scene.held;
  return nullptr;
}

std::string Names(const std::vector<std::string>& ids) { return scene::JoinList(ids); }

// "011_banana or 014_lemon", "a, b or c".
std::string Alternatives(const std::vector<std::string>& ids) {
  std::string out;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) out += i + 1 == ids.size() ? " or " : ", ";
    out += ids[i];
  }
  return out;
}

std::string Gerund(const std::string& verb) {
  std::string w = verb.substr(0, verb.find(' '));
  if (w.empty()) return "that";
  if (w.back() == 'e' && w.size() > 2 && w != "be") w.pop_back();
  if (w == "cut" || w == "hit" || w == "stab" || w == "chop" || w == "drop" || w == "slam")
    w += w.back();
  return w + "ing";
}

class Parser {
 public:
  Parser(std::string_view text, const scene::Scene& scene, const Discourse& discourse,
         const CommandOptions& options)
      : text_(text),
        scene_(scene),
        local_(discourse),
        lex_(*options.lexicon),
        tasks_(*options.tasks) {}

  CommandParse Run() {
    // An answer to a question waiting for one: the question's command, with the answer bound.
    if (local_.pending) {
      const Discourse::Pending pending = *local_.pending;
      local_.pending.reset();
      CommandOptions options;
      options.lexicon = &lex_;
      options.tasks = &tasks_;
      if (const auto ids = ResolveAnswer(text_, scene_, pending.question, options)) {
        if (!pending.question.phrase.empty()) bindings_[Key(pending.question.phrase)] = *ids;
        Changed();
        text_ = pending.command;
      }
    }
    t_ = Tokenize(text_);
    TakeOutKeepOthers();
    TakeOutTagQuestions();
    TakeOutRepairs();
    // "the can that's furthest to my right": the can furthest to my right.
    for (std::size_t i = 1; i + 2 < t_.size(); ++i) {
      if (Is(i, {"that", "which"}) && Is(i + 1, {"is", "are"}) &&
          Is(i + 2, {"furthest", "farthest", "closest", "nearest", "leftmost", "rightmost",
                     "biggest", "largest", "smallest", "tallest", "shortest"}))
        t_.erase(t_.begin() + static_cast<std::ptrdiff_t>(i), t_.begin() + static_cast<std::ptrdiff_t>(i + 2));
    }
    // "well away from", "well clear of": as far as "away from".
    for (std::size_t i = 0; i + 1 < t_.size(); ++i) {
      if (Is(i, {"well"}) && Is(i + 1, {"away", "clear", "back", "apart"})) t_.erase(t_.begin() + i);
    }
    std::vector<Span> spans = Clauses();
    std::vector<CFrame> frames;
    // What must not happen: places an object must not go ("don't put the apple in the bowl"),
    // objects not to touch ("don't move the plate").
    std::map<std::string, std::vector<Constraint>> forbidden;
    std::vector<std::string> must_leave;
    bool prohibited = false;
    for (std::size_t s = 0; s < spans.size(); ++s) {
      const Span& span = spans[s];
      viewpoint_ = span.viewpoint;
      // "what a mess!", "how lovely.": an exclamation says how the user feels, not what to do.
      if (s + 1 < spans.size() && Exclamation(span.begin, span.end)) {
        Note({"ignoring '" + Said(span.begin, span.end) + "'"});
        continue;
      }
      ClauseResult r = ParseClause(span.begin, span.end);
      // "the lemon, put it inside the blue mug": the object first, the command about it after.
      if (!r.topic.empty() && s + 1 < spans.size()) {
        r.issue = {};
        r.pointed = r.topic;
      }
      // "sort things out: fruit on the plate, …": what the words before the colon mean, the
      // clauses after it say.
      if (r.issue.kind != Issue::Kind::kNone && r.issue.kind != Issue::Kind::kQuestion &&
          s + 1 < spans.size() && spans[s + 1].elaborates) {
        Note({"taking '" + Said(span.begin, span.end) + "' as what follows the colon"});
        continue;
      }
      // "set the table: plate in the middle, mug to its right": the places said after the colon
      // are how; the task named before it is done by them.
      if (span.elaborates && r.ok() && !frames.empty() && !frames.back().task.empty() &&
          std::any_of(r.frames.begin(), r.frames.end(), [](const CFrame& f) {
            return !f.destination.empty() || f.to_user || !f.goals.empty();
          })) {
        Note({"taking what follows ':' as how to " + frames.back().task});
        frames.pop_back();
      }
      if (r.issue.kind != Issue::Kind::kNone) {
        Report(r.issue);
        return out_;
      }
      if (!r.pointed.empty()) {
        prohibited = true;  // something was said, though nothing is to be done for it
        for (const std::string& id : r.pointed) local_.Mention(id);
        if (r.pointed.size() > 1) local_.last_group = r.pointed;
        it_ = r.pointed.back();
        Changed();
        continue;
      }
      if (r.prohibition) {
        prohibited = true;
        for (const CFrame& f : r.frames) {
          for (const std::string& id : f.objects) {
            if (r.must_leave) must_leave.push_back(id);
            local_.Mention(id);  // "don't put the apple in the bowl, put it on the plate"
            it_ = id;
            Changed();
            if (f.destination.empty() && !f.to_user) {
              out_.keep.push_back(id);
              continue;
            }
            for (const Constraint& c : f.destination) forbidden[id].push_back(c.Not());
            if (f.to_user) {
              forbidden[id].push_back(
                  Constraint::InRegion(Region::kFrontSide, constraints::Frame::kUser).Not());
            }
          }
        }
        continue;
      }
      for (CFrame& f : r.frames) {
        f.keep_others = keep_others_;
        Remember(f);
      }
      if (span.before_previous && !frames.empty()) {
        frames.insert(frames.end() - 1, r.frames.begin(), r.frames.end());
      } else {
        frames.insert(frames.end(), r.frames.begin(), r.frames.end());
      }
    }
    // "the plum shouldn't be on the plate" with no clause saying where it goes: elsewhere.
    for (const std::string& id : must_leave) {
      const bool moved = std::any_of(frames.begin(), frames.end(), [&](const CFrame& f) {
        return std::any_of(f.goals.begin(), f.goals.end(),
                           [&](const GoalItem& g) { return g.object == id && !g.transient; });
      });
      const Object* o = scene_.Find(id);
      if (moved || !o) continue;
      CFrame f;
      f.action = Action::kPlace;
      f.objects = {id};
      f.keep_others = keep_others_;
      f.goals.push_back({id, {Constraint::At(o->FootprintCentroid(), kElsewhere).Not()}, false, {}});
      frames.push_back(f);
    }
    for (CFrame& f : frames) {
      for (GoalItem& g : f.goals) {
        const auto it = forbidden.find(g.object);
        if (it != forbidden.end() && !g.transient)
          g.constraints.insert(g.constraints.end(), it->second.begin(), it->second.end());
      }
    }
    if (frames.empty() && !prohibited) {
      out_.refusal = Refusal::kNotUnderstood;
      out_.reason = "I do not understand \"" + text_ + "\"";
      return out_;
    }
    // "take the orange out of the bowl" said last: out of it and set down, not held on.
    // ("pick the can up off the block", "lift the apple off the plate": into the hand, as said.)
    auto holds_up = [](const std::string& verb) {
      for (const std::string& w : language::Words(verb)) {
        if (w == "pick" || w == "lift" || w == "grab" || w == "hold" || w == "raise") return true;
      }
      return false;
    };
    // (There may be no frame at all: "don't move the plate" only forbids.)
    if (!frames.empty() && frames.back().action == Action::kPick &&
        !frames.back().source.empty() && !holds_up(frames.back().verb)) {
      CFrame& last = frames.back();
      if (const Object* box = scene_.Find(last.source)) {
        last.action = Action::kPlace;
        last.destination = {Constraint::Relative(
            box->is_container() ? Relation::kInside : Relation::kOnTopOf, {box->id}).Not()};
        last.goals.clear();
        FinishFrame(last);
      }
    }
    // "grab the lemon and the orange and put them on the plate": the place moves each of them
    // in turn; a pick of several first would need several hands.
    for (std::size_t i = 0; i + 1 < frames.size();) {
      const CFrame& pick = frames[i];
      const CFrame& next = frames[i + 1];
      const bool covered = pick.action == Action::kPick && pick.objects.size() > 1 &&
                           std::all_of(pick.objects.begin(), pick.objects.end(), [&](const auto& id) {
                             return std::find(next.objects.begin(), next.objects.end(), id) !=
                                    next.objects.end();
                           });
      if (covered) {
        frames.erase(frames.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
    // "tidy up the tools, put them all on the right side": the second says how to do the first;
    // a task over named objects that a later frame places is done by that frame.
    for (std::size_t i = 0; i + 1 < frames.size();) {
      const CFrame& task = frames[i];
      const bool covered =
          !task.task.empty() && !task.objects.empty() &&
          std::all_of(task.objects.begin(), task.objects.end(), [&](const std::string& id) {
            return std::any_of(frames.begin() + static_cast<std::ptrdiff_t>(i) + 1, frames.end(),
                               [&](const CFrame& later) {
                                 return std::find(later.objects.begin(), later.objects.end(),
                                                  id) != later.objects.end();
                               });
          });
      if (covered) {
        frames.erase(frames.begin() + static_cast<std::ptrdiff_t>(i));
      } else {
        ++i;
      }
    }
    // "put the bleach in my mug": refused, nothing moved.
    for (const CFrame& f : frames) {
      if (const std::string why = Hazardous(f); !why.empty()) {
        out_.refusal = Refusal::kUnsafe;
        out_.reason = why;
        return out_;
      }
    }
    out_.frames = std::move(frames);
    return out_;
  }

 private:
  // Why a frame's goals would put something where it must never go (Lexicon::Hazards), or "".
  std::string Hazardous(const CFrame& f) const {
    for (const GoalItem& g : f.goals) {
      const Object* o = scene_.Find(g.object);
      if (!o && scene_.held && scene_.held->id == g.object) o = &*scene_.held;
      if (!o) continue;
      for (const Constraint& c : g.constraints) {
        if (c.negated || (c.relation != Relation::kInside && c.relation != Relation::kOnTopOf))
          continue;
        for (const std::string& id : c.reference) {
          const Object* r = scene_.Find(id);
          if (!r) continue;
          for (const Lexicon::Hazard& h : lex_.Hazards()) {
            if (!o->HasCategory(h.object)) continue;
            for (const std::string& into : h.into) {
              if (r->HasCategory(into)) {
                return "I will not put " + o->id + (c.relation == Relation::kInside ? " in " : " on ") +
                       r->id + ": " + h.why;
              }
            }
          }
        }
      }
    }
    return "";
  }

  // ---- Words ---------------------------------------------------------------------------------

  bool Is(std::size_t i, std::initializer_list<std::string_view> words) const {
    return i < t_.size() && !t_[i].separator &&
           std::find(words.begin(), words.end(), t_[i].text) != words.end();
  }
  bool Sep(std::size_t i) const { return i < t_.size() && t_[i].separator; }
  std::string Words(std::size_t b, std::size_t e) const { return JoinWords(t_, b, e); }
  std::string Said(std::size_t b, std::size_t e) const {
    return language::Quote(text_, t_, b, e);
  }
  static std::string Key(std::string_view phrase) { return JoinedWords(phrase); }

  // "don't touch anything else": taken out of the words, a flag of every frame.
  void TakeOutKeepOthers() {
    for (std::size_t i = 0; i < t_.size();) {
      if (const auto end = lex_.KeepOthers().LongestAt(t_, i)) {
        std::size_t from = i;
        while (from > 0 && (Sep(from - 1) || Is(from - 1, {"and", "but", "please"}))) --from;
        t_.erase(t_.begin() + static_cast<std::ptrdiff_t>(from),
                 t_.begin() + static_cast<std::ptrdiff_t>(*end));
        keep_others_ = true;
        i = from;
        continue;
      }
      ++i;
    }
  }

  // ", right?", ", capisce?": a question tag after a comma, ending the sentence: one or two words
  // of the tag list, or one word the lexicon does not know. Taken out, with a note for the
  // unknown word.
  void TakeOutTagQuestions() {
    for (std::size_t i = 0; i + 2 < t_.size(); ++i) {
      if (!Sep(i) || t_[i].text != ",") continue;
      std::size_t end = i + 1;
      while (end < t_.size() && !Sep(end) && end - i <= 2) ++end;
      if (end >= t_.size() || t_[end].text != "?" || end == i + 1) continue;
      const bool tag = lex_.TagQuestions().LongestAt(t_, i + 1) == end;
      const bool unknown = end == i + 2 && !lex_.Knows(t_[i + 1].text) &&
                           !language::IsNumber(t_[i + 1].text) && !NamesSceneWord(t_[i + 1].text);
      if (!tag && !unknown) continue;
      if (unknown) Note({"ignoring '" + t_[i + 1].text + "'"});
      t_.erase(t_.begin() + static_cast<std::ptrdiff_t>(i),
               t_.begin() + static_cast<std::ptrdiff_t>(end));
    }
  }

  // "what a mess", "what a lovely day", "how nice", "wow", "ugh": a sentence that exclaims.
  bool Exclamation(std::size_t b, std::size_t e) const {
    static const WordSet interjections = {"wow", "ugh", "yikes", "oops", "whoa", "jeez", "gosh",
                                          "hmm", "huh", "phew", "ouch", "yay", "damn", "blimey",
                                          "oh", "no", "my", "god", "man", "boy", "dear"};
    while (b < e && (Sep(b) || interjections.count(t_[b].text))) ++b;
    while (e > b && Sep(e - 1)) --e;
    if (b >= e) return true;  // "oh no!", "wow."
    if (Is(b, {"what"}) && Is(b + 1, {"a", "an"})) return true;
    return Is(b, {"how"}) && b + 2 >= e && !Is(b + 1, {"about", "far", "much", "many"});
  }

  // "move the thingamajig, the marker I mean, next to the scissors", "the plum, I mean the
  // peach, on the plate", "the cup, or rather the mug, …": the words said again replace the noun
  // phrase before the comma (from its determiner).
  void TakeOutRepairs() {
    static const WordSet kDeterminers = {"the", "a", "an", "that", "this", "my", "your", "those",
                                         "these", "some"};
    for (std::size_t c = 1; c + 1 < t_.size(); ++c) {
      if (!Sep(c) || t_[c].text != ",") continue;
      std::size_t from = c + 1, to = c + 1, said_end = 0;
      if (Is(c + 1, {"i"}) && Is(c + 2, {"mean", "meant"})) {
        from = to = c + 3;  // ", I mean the peach,"
        while (to < t_.size() && !Sep(to)) ++to;
        said_end = to;
      } else if (Is(c + 1, {"or"}) && Is(c + 2, {"rather"})) {
        from = to = c + 3;
        while (to < t_.size() && !Sep(to)) ++to;
        said_end = to;
      } else {
        while (to < t_.size() && !Sep(to) && !(Is(to, {"i"}) && Is(to + 1, {"mean", "meant"}))) ++to;
        if (!(Is(to, {"i"}) && Is(to + 1, {"mean", "meant"}))) continue;
        said_end = to + 2;  // ", the marker I mean,"
      }
      if (from >= to || !kDeterminers.count(t_[from].text)) continue;
      std::size_t wrong = c;
      while (wrong > 0 && !Sep(wrong - 1) && !kDeterminers.count(t_[wrong - 1].text)) --wrong;
      if (wrong == 0 || Sep(wrong - 1)) continue;
      --wrong;  // the determiner
      Note({"taking '" + Said(from, to) + "' for '" + Said(wrong, c) + "'"});
      std::size_t end = said_end;
      if (end < t_.size() && Sep(end) && t_[end].text == ",") ++end;
      Tokens corrected(t_.begin() + static_cast<std::ptrdiff_t>(from),
                       t_.begin() + static_cast<std::ptrdiff_t>(to));
      t_.erase(t_.begin() + static_cast<std::ptrdiff_t>(wrong),
               t_.begin() + static_cast<std::ptrdiff_t>(end));
      t_.insert(t_.begin() + static_cast<std::ptrdiff_t>(wrong), corrected.begin(), corrected.end());
      c = wrong;
    }
  }

  // Whether a noun phrase goes on with a description after its head ("the fruit in the bowl",
  // "the mug that is on the plate").
  bool Described(std::size_t b, std::size_t e) const {
    for (std::size_t i = b + 1; i < e; ++i) {
      if (StartsLocation(i, e) || Is(i, {"that", "which", "from"})) return true;
    }
    return false;
  }

  // A word of an object's id or name in the scene ("toolbox", "jar").
  bool NamesSceneWord(const std::string& word) const {
    for (const scene::Object& o : scene_.objects) {
      for (const std::string& w : language::Words(o.id + " " + o.name)) {
        if (w == word) return true;
      }
    }
    return false;
  }

  // Openers: politeness, fillers, joining words at the start of a clause.
  std::size_t SkipOpeners(std::size_t p, std::size_t e) const {
    for (bool moved = true; moved && p < e;) {
      moved = false;
      if (Sep(p) || Is(p, {"and", "then", "first", "firstly", "also", "to", "start", "by", "but",
                           "so", "now", "please", "just", "oh", "ok", "okay", "next"})) {
        // "to the left", "next to": not openers when a location starts there ("please to put"
        // is an opener: a verb follows).
        if ((Is(p, {"to"}) || Is(p, {"next"})) && StartsLocation(p, e) &&
            !(Is(p, {"to"}) && lex_.VerbAt(t_, p + 1)))
          return p;
        ++p;
        moved = true;
        continue;
      }
      if (const auto end = lex_.Politeness().LongestAt(t_, p); end && *end <= e) {
        p = *end;
        moved = true;
        continue;
      }
      if (const auto end = lex_.Fillers().LongestAt(t_, p); end && *end <= e && *end < e &&
                                                          !StartsLocation(p, e)) {
        p = *end;
        moved = true;
        continue;
      }
      // "hey buddy, …", "robot, …": who is addressed, before a comma.
      if (const auto end = lex_.Vocatives().LongestAt(t_, p); end && *end < e && Sep(*end)) {
        p = *end;
        moved = true;
      }
    }
    return p;
  }

  // Closers: "please", "thanks", "for me", "will you" at the end of a clause.
  std::size_t TrimClosers(std::size_t b, std::size_t e) const {
    for (bool moved = true; moved && e > b;) {
      moved = false;
      if (Sep(e - 1)) {
        --e;
        moved = true;
        continue;
      }
      if (const auto start = lex_.Closers().LongestEndingAt(t_, b, e)) {
        e = *start;
        moved = true;
        continue;
      }
      // ", robot", ", my friend": who is addressed, after a comma.
      if (const auto start = lex_.Vocatives().LongestEndingAt(t_, b, e);
          start && *start > b && Sep(*start - 1)) {
        e = *start;
        moved = true;
        continue;
      }
      // "pick up the scissors carefully": how, which changes nothing here.
      if (e - 1 > b && !Sep(e - 1) && t_[e - 1].text.size() > 3 &&
          t_[e - 1].text.compare(t_[e - 1].text.size() - 2, 2, "ly") == 0 &&
          lex_.Fillers().LongestEndingAt(t_, b, e)) {
        --e;
        moved = true;
      }
    }
    return e;
  }

  bool StartsLocation(std::size_t p, std::size_t e) const {
    if (p >= e) return false;
    static const WordSet starts = {"to",     "on",    "in",      "into",  "onto",   "next",
                                   "near",   "beside", "behind", "between", "left", "right",
                                   "inside", "at",    "by",      "close", "far",   "away",
                                   "in front"};
    return starts.count(t_[p].text) > 0;
  }

  // A new command starts at `p`: a verb, a request or politeness before one.
  bool StartsCommand(std::size_t p, std::size_t e) const {
    p = SkipOpeners(p, e);
    if (p >= e) return false;
    if ((Is(p, {"do"}) && Is(p + 1, {"not"})) || Is(p, {"never"})) return true;
    if (lex_.Requests().LongestAt(t_, p)) return true;
    if (Is(p, {"where", "can", "could", "would", "will"})) return true;
    const auto verb = lex_.VerbAt(t_, p);
    if (!verb) return false;
    // "the plum left of the plate": "left" is no verb; the words after a verb are not a
    // location ("set the table" is a task, "put" a verb).
    return !StartsLocation(p, e) || verb->lemma.find(' ') != std::string::npos;
  }

  // ---- Clauses --------------------------------------------------------------------------------

  std::vector<Span> Clauses() const {
    std::vector<Span> out;
    Span current{};
    bool before = false;
    auto flush = [&](std::size_t end) {
      current.end = end;
      if (current.end > current.begin) {
        current.before_previous = before;
        out.push_back(current);
      }
      current.elaborates = false;
      before = false;
    };
    // A viewpoint said first, before a comma, holds for the sentence.
    auto sentence_start = [&](std::size_t at) {
      current.viewpoint.clear();
      if (at >= t_.size()) return at;
      const std::string rest(text_.substr(t_[at].begin));
      PhraseOptions options;
      options.lexicon = &lex_;
      const std::size_t n = LeadingViewpointLength(rest, scene_, options);
      if (n > 0 && Sep(at + n) && t_[at + n].text == ",") {
        current.viewpoint = Said(at, at + n);
        return at + n + 1;
      }
      return at;
    };
    current.begin = sentence_start(0);
    for (std::size_t i = current.begin; i < t_.size();) {
      if (Sep(i) && t_[i].text == ":" && i > current.begin && i + 1 < t_.size()) {
        flush(i);
        current.begin = ++i;
        current.elaborates = true;
        continue;
      }
      if (t_[i].ends_sentence()) {
        flush(i);
        current.begin = sentence_start(++i);
        i = current.begin;
        continue;
      }
      if (Is(i, {"but", "and"}) && Is(i + 1, {"first", "before"})) {
        flush(i);
        before = true;
        i += Is(i + 2, {"that"}) ? 3 : 2;
        current.begin = i;
        continue;
      }
      if (Is(i, {"before"}) && Is(i + 1, {"that"})) {
        flush(i);
        before = true;
        i += 2;
        current.begin = i;
        continue;
      }
      bool cut = false;
      std::size_t skip = 0;
      if (Is(i, {"and"}) && Is(i + 1, {"then"})) {
        cut = true;
        skip = 2;
      } else if (Is(i, {"after"}) && Is(i + 1, {"that", "which", "this"})) {
        cut = true;
        skip = 2;
      } else if (Is(i, {"once"}) && Is(i + 1, {"done", "that's", "that"})) {
        cut = true;
        skip = Is(i + 2, {"is", "done"}) ? 3 : 2;
      } else if (i > current.begin && !t_[i].separator && kStrongSeparators.count(t_[i].text)) {
        cut = !(Is(i, {"next"}) && Is(i + 1, {"to"}));
        skip = 1;
      } else if ((Is(i, {"and", "but", "or"}) || (Sep(i) && t_[i].text == ",")) &&
                 StartsCommand(i + 1, t_.size()) && SkipOpeners(current.begin, i + 1) < i) {
        // (Not after openers alone: "go ahead and put …", "okay, put …".)
        cut = true;
        skip = 1;
      }
      if (cut) {
        flush(i);
        i += skip;
        current.begin = i;
        continue;
      }
      ++i;
    }
    flush(t_.size());
    return out;
  }

  // ---- Reading a clause -------------------------------------------------------------------------

  ClauseResult ParseClause(std::size_t b, std::size_t e) {
    // "lemon, please": a bare object said politely is asked for.
    polite_ = false;
    for (std::size_t i = b; i < e; ++i) polite_ = polite_ || Is(i, {"please", "plz", "pls"});
    std::size_t p = SkipOpeners(b, e);
    e = TrimClosers(p, e);
    ClauseResult out;
    if (p >= e) return out;  // "thank you", "okay": nothing to do
    // "thank you so much for that", "thanks, that's great": thanks, whatever follows.
    if (Is(p, {"thank", "thanks", "cheers"})) return out;  // ("thx" is read as "thanks")
    // "see the plum?", "there's a mug": pointing at something.
    if (const auto end = lex_.Pointing().LongestAt(t_, p); end && *end < e) {
      Resolved objects;
      Issue issue;
      if (ResolveObjects(*end, e, &objects, &issue)) {
        out.pointed = objects.ids;
        Note(objects.notes);
        return out;
      }
    }
    // "I'm thirsty", "I am so hungry": a need, met by giving something that meets it.
    if (auto need = Need(p, e)) return *need;
    // "I'm sitting on the other side", "I am over here": where the user is; the user's side of
    // the table is the side across from the robot.
    if (Is(p, {"i", "we"}) && Is(p + 1, {"am", "are", "m", "re"}) &&
        Is(p + 2, {"sitting", "standing", "seated", "over", "at", "on", "here", "right"})) {
      Note({"taking '" + Said(p, e) + "' as where you are: your side is the one across from me"});
      return out;
    }
    // "not that one, the orange", "the lemon, not the banana": the object corrected.
    {
      const auto [from, to] = WithoutCorrection(p, e);
      p = from;
      e = to;
      if (p >= e) return out;
    }
    // "keep the pitcher (well) away from the soup can": a place it is to have.
    if (Is(p, {"keep"})) {
      ClauseResult kept = ObjectAndPlace(Action::kPlace, p + 1, e, false);
      if (kept.ok() && !kept.frames.front().destination.empty()) return kept;
    }
    // "use the tray to carry the apple over", "using the clamp, hold the block": the instrument
    // is the robot's choice; the clause after it says what to do.
    if (Is(p, {"use", "using"})) {
      for (std::size_t k = p + 2; k + 1 < e; ++k) {
        const bool purpose = Is(k, {"to"}) || Sep(k);
        const std::size_t at = Is(k, {"to"}) ? k + 1 : SkipOpeners(k + 1, e);
        if (!purpose || at >= e || !lex_.VerbAt(t_, at)) continue;
        Note({"taking '" + Said(p, k) + "' as up to me: I use my gripper"});
        return ParseClause(at, e);
      }
      // "using the clamp, put …": the clause after the comma says what.
      if (Is(p, {"using"})) {
        bool verb = false;
        for (std::size_t k = p + 1; k < e && !verb; ++k) {
          const auto v = lex_.VerbAt(t_, k);
          // Not a noun after a determiner or a side: "your left hand", "the right gripper".
          verb = v && !Is(k, {"left"}) && !CannotEndNounPhrase(t_[k - 1].text) &&
                 !Is(k - 1, {"left", "right"});
        }
        if (!verb) {
          Note({"taking '" + Said(p, e) + "' as up to me: I use my gripper"});
          return out;
        }
      }
    }
    // "do the same with the peach", "same for the plum", "repeat that for the lemon": what was
    // done last, for another object.
    {
      std::size_t k = p;
      if (Is(k, {"do", "repeat"})) ++k;
      if (Is(k, {"the"})) ++k;
      const bool same = Is(k, {"same"}) || (Is(p, {"repeat"}) && Is(k, {"that", "it", "this"}));
      if (same) {
        ++k;
        if (Is(k, {"thing", "again"})) ++k;
        if (Is(k, {"with", "for", "to"}) && k + 1 < e &&
            (previous_ || local_.last_action)) {
          return Verbless(previous_ ? previous_->action : *local_.last_action, k + 1, e, false);
        }
      }
    }
    // "the banana and the peach are lying around", "the plum shouldn't be on the plate".
    if (auto statement = Statement(p, e)) return *statement;
    // "don't put the apple in the bowl", "never move the plate": a prohibition.
    if ((Is(p, {"do"}) && Is(p + 1, {"not"})) || Is(p, {"never"})) {
      const std::size_t at = SkipOpeners(p + (Is(p, {"never"}) ? 1 : 2), e);
      if (const auto verb = lex_.VerbAt(t_, at)) {
        ClauseResult r;
        if (verb->action == Action::kUnsupported || verb->action == Action::kUnsafe) {
          // "don't touch the plate": the objects stay where they are.
          Resolved objects;
          if (ResolveObjects(verb->end, e, &objects, &r.issue)) {
            CFrame f;
            f.objects = objects.ids;
            r.frames = {f};
          }
          if (r.issue.kind == Issue::Kind::kUnknown) r.issue = {};
        } else {
          r = ParseClause(at, e);
        }
        r.prohibition = true;
        return r;
      }
    }
    // Requests without a verb.
    if (const auto end = lex_.Requests().LongestAt(t_, p); end && *end < e) {
      const std::string kind = lex_.RequestKind(Words(p, *end));
      std::size_t at = *end;
      if (Is(at, {"you"}) && Is(at + 1, {"to"})) at += 2;  // "i'd like you to"
      if (const auto verb = lex_.VerbAt(t_, at); verb && !StartsLocation(at, e)) {
        return WithVerb(*verb, at, e);
      }
      return Verbless(kind == "give" ? Action::kGive : Action::kPlace, at, e, true);
    }
    if (Is(p, {"where"})) {
      std::size_t at = p + 1;
      while (Is(at, {"is", "are", "'s", "s", "did", "you", "put", "the"}) && !Is(at, {"the"})) ++at;
      return Show(at, e);
    }
    if (Is(p, {"show", "find", "locate"}) && !lex_.Exceptions().LongestAt(t_, p)) {
      std::size_t at = p + 1;
      if (Is(at, {"me"})) ++at;
      if (Is(at, {"where"})) {
        ++at;
        return Show(at, e);
      }
    }
    if (const auto verb = lex_.VerbAt(t_, p)) {
      // "left of the plate" after a comma is a location, not the verb "left".
      if (!(verb->lemma == "leave" && Is(p, {"left"})) || !StartsLocation(p, e)) {
        return WithVerb(*verb, p, e);
      }
    }
    // A task named without a verb of the lexicon ("breakfast, please").
    if (const auto task = tasks_.TaskIn(t_, p, e)) return Task(*task, p, e);
    return Verbless(previous_ ? previous_->action : Action::kPlace, p, e, false);
  }

  ClauseResult WithVerb(const VerbMatch& verb, std::size_t p, std::size_t e) {
    ClauseResult out;
    const std::size_t after = verb.end;
    switch (verb.action) {
      case Action::kUnsupported:
        return Refuse(Refusal::kUnsupportedAction,
                      Gerund(verb.lemma) + " is not something I can do: I can pick up, move and "
                                           "place objects on the table");
      case Action::kUnsafe:
        return Refuse(Refusal::kUnsafe, "I will not " + verb.lemma +
                                            " anything: it could break it or hurt someone");
      case Action::kShow:
        return Show(after, e);
      case Action::kSwap:
        return Swap(after, e);
      case Action::kMake:
      case Action::kClear:
      case Action::kArrange:
      case Action::kStack:
      case Action::kGather:
      case Action::kFill:
      case Action::kEmpty: {
        // A task of the library, or the action over the objects the user names.
        ClauseResult as_place;
        if (verb.action == Action::kArrange) as_place = ObjectAndPlace(Action::kPlace, after, e, true);
        if (as_place.ok() && !as_place.frames.front().destination.empty()) return as_place;
        if (const auto task = tasks_.TaskIn(t_, p, e)) return Task(*task, p, e);
        if (verb.action == Action::kMake) break;
        // "clear the fruit off the table", "clear the cans from the table": clearing the table
        // of what they name.
        if (verb.action == Action::kClear) {
          for (std::size_t i = after; i + 2 < e + 1 && i + 1 < e; ++i) {
            if (!Is(i, {"off", "from"}) || !Is(i + 1, {"the"}) || !Is(i + 2, {"table"})) continue;
            static const Tokens kClearTheTable = Tokenize("clear the table");
            if (const auto task = tasks_.TaskIn(kClearTheTable, 0, kClearTheTable.size()))
              return Task(*task, p, e);
          }
        }
        return Collective(verb, after, e);
      }
      default:
        break;
    }
    if (verb.action == Action::kMake) {
      if (const auto task = tasks_.TaskIn(t_, p, e)) return Task(*task, p, e);
      if (auto room = MakeRoom(after, e)) return *room;
      if (auto made = MadeOf(after, e)) return *made;
      // "make coffee", "build a house": making things is not something it does; it makes
      // arrangements of what is on the table.
      std::vector<std::string> tasks;
      for (const TaskSpec& spec : tasks_.tasks()) tasks.push_back(spec.name);
      std::string said = Words(p, e);  // "make me a sandwich": "make you a sandwich"
      if (Is(after, {"me", "us"}))
        said = Words(p, after) + " you" + (after + 1 < e ? " " + Words(after + 1, e) : "");
      return Refuse(Refusal::kUnsupportedAction,
                    "I cannot " + said + ": I only arrange the objects on the table (I can " +
                        scene::JoinList(tasks) + ")");
    }
    ClauseResult r = ObjectAndPlace(verb.action, after, e, true);
    for (CFrame& f : r.frames) {
      if (f.verb.empty()) f.verb = verb.lemma;
    }
    if (r.ok() && (!r.frames.front().destination.empty() || r.frames.front().to_user ||
                   verb.action == Action::kPick || verb.action == Action::kRelease)) {
      return r;
    }
    // "set the table", "lay the table": a task whose words a verb reading cannot place.
    if (const auto task = tasks_.TaskIn(t_, p, e)) return Task(*task, p, e);
    if (r.ok()) return r;
    // The verb serves two halves: "put the pear on the plate and the plum in the bowl".
    if (auto both = Coordinated(verb.action, after, e)) return *both;
    return r;
  }

  // "make a bowl of oranges", "make me a plate of apples": the objects named go in (or on) the
  // dish named. Nothing when the words are not "a <dish> of <objects>".
  std::optional<ClauseResult> MadeOf(std::size_t at, std::size_t e) {
    if (Is(at, {"me", "us"})) ++at;
    if (!Is(at, {"a", "an"})) return std::nullopt;
    std::size_t of = at + 2;
    while (of < e && !Is(of, {"of"}) && !Sep(of)) ++of;
    if (of + 1 >= e || !Is(of, {"of"})) return std::nullopt;
    Resolved dish, objects;
    Issue dish_issue, object_issue;
    if (!ResolveObjects(at + 1, of, &dish, &dish_issue) || dish.ids.size() != 1) return std::nullopt;
    const Object* box = scene_.Find(dish.ids.front());
    if (!box || (!box->is_container() && !box->is_support())) return std::nullopt;
    const std::size_t what = of + 1;
    ClauseResult out;
    std::optional<Collectively> collectively;
    collectively.emplace(&collective_);  // "a bowl of fruit": all of it
    if (!ResolveObjects(what, e, &objects, &object_issue, {box->id})) {
      if (object_issue.kind == Issue::Kind::kUnknown) return std::nullopt;
      out.issue = object_issue;
      return out;
    }
    CFrame f;
    f.action = Action::kPlace;
    f.objects = objects.ids;
    f.destination = {Constraint::Relative(
        box->is_container() ? Relation::kInside : Relation::kOnTopOf, {box->id})};
    f.said = Said(at, e);
    Note(objects.notes);
    FinishFrame(f);
    out.frames = {f};
    return out;
  }

  // "make some room in the middle", "clear a space on the left for the bowl": what stands there
  // goes elsewhere (but what the room is for). Nothing when the words are not about room.
  std::optional<ClauseResult> MakeRoom(std::size_t at, std::size_t e) {
    while (Is(at, {"some", "a", "little", "bit", "more", "enough", "me", "us"})) ++at;
    if (!Is(at, {"room", "space"})) return std::nullopt;
    ++at;
    // "for the bowl": the object the room is for stays out of it; its place is said after.
    std::vector<std::string> keep;
    std::size_t place_end = e;
    for (std::size_t k = at; k + 1 < e; ++k) {
      if (!Is(k, {"for"})) continue;
      Resolved what;
      Issue ignored;
      if (ResolveObjects(k + 1, e, &what, &ignored)) {
        keep = what.ids;
        place_end = k;
        break;
      }
    }
    while (place_end > at && Sep(place_end - 1)) --place_end;
    ClauseResult out;
    if (at >= place_end) {
      out.issue.kind = Issue::Kind::kQuestion;
      out.issue.question.text = "Where should I make room? Say a place, e.g. 'in the middle'.";
      return out;
    }
    std::vector<Constraint> region;
    try {
      region = ParsePlace(Said(at, place_end), "__room__").constraints;
    } catch (const scene::InputError&) {
      return std::nullopt;
    }
    if (region.empty() || std::any_of(region.begin(), region.end(), [](const Constraint& c) {
          return c.negated || (c.relation == Relation::kInRegion && c.region == Region::kAnywhere);
        }))
      return std::nullopt;
    std::vector<Constraint> away;
    for (const Constraint& c : region) away.push_back(c.Not());
    auto move = [&](std::vector<std::string> ids, const std::vector<Constraint>& to) {
      CFrame f;
      f.action = Action::kPlace;
      f.objects = std::move(ids);
      f.destination = to;
      f.said = Said(at, e);
      FinishFrame(f);
      out.frames.push_back(f);
    };
    for (const Object& o : scene_.objects) {
      if (std::find(keep.begin(), keep.end(), o.id) != keep.end()) continue;
      bool reference = false;  // "room next to the plate": not the plate
      for (const Constraint& c : region)
        reference = reference ||
                    std::find(c.reference.begin(), c.reference.end(), o.id) != c.reference.end();
      if (reference) continue;
      bool there = true;
      try {
        for (const auto& check :
             constraints::CheckInScene(scene_, constraints::ConstraintSet::For(o.id, region)))
          there = there && check.holds;
      } catch (const scene::InputError&) {
        there = false;
      }
      if (there) move({o.id}, away);
    }
    // Nothing stands there: the room is there already, as every object's goal says.
    if (out.frames.empty()) {
      Note({"there is room " + Said(at, place_end) + " already"});
      for (const Object& o : scene_.objects) {
        if (std::find(keep.begin(), keep.end(), o.id) != keep.end()) continue;
        move({o.id}, away);
        break;  // one says it: the goals are judged on the scene, not on the frames
      }
    }
    // "room in the middle for the plate": then the plate goes there.
    if (!keep.empty()) move(keep, region);
    return out;
  }

  // A verb (or none) serving both halves: "the pear on the plate and the plum in the bowl". When
  // the first half reads and the second names something wrong, that is the clause's issue.
  std::optional<ClauseResult> Coordinated(Action action, std::size_t at, std::size_t e) {
    std::optional<ClauseResult> failed;
    for (std::size_t k = at + 1; k + 1 < e; ++k) {
      if (!Is(k, {"and"}) && !(Sep(k) && t_[k].text == ",")) continue;
      if (++clause_splits_ > kMaxClauseSplits) break;
      ClauseResult left = ObjectAndPlace(action, at, k, true);
      if (!left.ok() || (left.frames.front().destination.empty() && !left.frames.front().to_user))
        continue;
      Remember(left.frames.back());
      std::size_t from = k + 1;
      while (from < e && (Is(from, {"and", "then"}) || Sep(from))) ++from;
      ClauseResult right = Verbless(action, from, e, false);
      Forget();
      if (!right.ok()) {
        if (!failed && (right.issue.kind == Issue::Kind::kRefusal ||
                        right.issue.kind == Issue::Kind::kQuestion))
          failed = right;
        continue;
      }
      left.frames.insert(left.frames.end(), right.frames.begin(), right.frames.end());
      return left;
    }
    return failed;
  }

  // No verb: as the clause before ("then the plum too"), or a place ("pear to the plate").
  ClauseResult Verbless(Action action, std::size_t at, std::size_t e, bool request) {
    if (action == Action::kPick || action == Action::kRelease || action == Action::kShow ||
        action == Action::kSwap || action == Action::kMake || action == Action::kClear ||
        action == Action::kArrange || action == Action::kStack || action == Action::kGather ||
        action == Action::kFill || action == Action::kEmpty) {
      action = Action::kPlace;
    }
    // "and the spam too", "then the plum": the same as before, for another object.
    const bool also = Is(at > 0 ? at - 1 : at, {"and", "then", "now", "also"}) ||
                      Is(e - 1, {"too", "also", "well", "again"}) || Is(e, {"too", "also", "as"});
    // The command before, in a session: "give me the orange" → "now the lemon too".
    const bool session_before =
        local_.last_action && (!local_.last_destination.empty() || local_.last_to_user);
    ClauseResult r = ObjectAndPlace(action, at, e,
                                    request || polite_ || previous_ != nullptr || session_before ||
                                        (also && !local_.last_destination.empty()));
    if (!r.ok()) {
      if (r.issue.kind == Issue::Kind::kNone || r.issue.kind == Issue::Kind::kUnknown) {
        if (auto both = Coordinated(action, at, e)) return *both;
      }
      if (r.issue.kind == Issue::Kind::kNone) {
        Resolved whole;
        Issue ignored;
        if (!request && ResolveObjects(at, e, &whole, &ignored)) r.topic = whole.ids;
        r.issue.kind = Issue::Kind::kRefusal;
        r.issue.refusal = Refusal::kNotUnderstood;
        r.issue.reason = "I do not understand \"" + Said(at, e) + "\"";
      }
      return r;
    }
    // "then the plum too": the place of the clause before, or of the command before ("and the
    // spam too" in a session).
    CFrame& f = r.frames.front();
    // The clause said where ("next to each other" is said in the goals alone).
    const bool placed = !f.destination.empty() || f.to_user || SaysWhere(f);
    if (!placed && previous_ && !request) {
      f.action = previous_->action;
      f.destination = previous_->destination;
      f.otherwise = previous_->otherwise;
      f.to_user = previous_->to_user;
      RebuildGoals(f);
    } else if (!placed && !request && session_before) {
      f.action = *local_.last_action;
      f.to_user = local_.last_to_user;
      if (!f.to_user) f.destination = local_.last_destination;
      RebuildGoals(f);
    } else if (!placed && !request && also &&
               !local_.last_destination.empty()) {
      f.action = Action::kPlace;
      f.destination = local_.last_destination;
      RebuildGoals(f);
    } else if (!placed && (polite_ || request)) {
      // "lemon, please", "I'd like the apple": asked for.
      f.action = Action::kGive;
      f.to_user = true;
      RebuildGoals(f);
    } else if (!placed && action != Action::kGive) {
      // A bare object with no verb and no place is no command.
      ClauseResult none;
      none.issue.kind = Issue::Kind::kRefusal;
      none.issue.refusal = Refusal::kNotUnderstood;
      none.issue.reason = "what should I do with " + Names(f.objects) + "?";
      none.topic = f.objects;
      return none;
    }
    return r;
  }

  // Whether a frame's goals say a place of their own beyond "somewhere else".
  static bool SaysWhere(const CFrame& f) {
    for (const GoalItem& g : f.goals) {
      for (const Constraint& c : g.constraints) {
        if (!(c.relation == Relation::kAt && c.negated)) return true;
      }
    }
    return false;
  }

  ClauseResult Show(std::size_t at, std::size_t e) {
    ClauseResult out;
    Resolved objects;
    if (!ResolveObjects(at, e, &objects, &out.issue)) return out;
    CFrame f;
    f.action = Action::kShow;
    f.objects = objects.ids;
    f.said = Said(at, e);
    out.frames.push_back(f);
    Note(objects.notes);
    return out;
  }

  // The clause without the part that says which object is not meant: "not that one, the
  // orange" → "the orange"; "the lemon, not the banana" → "the lemon".
  std::pair<std::size_t, std::size_t> WithoutCorrection(std::size_t p, std::size_t e) {
    // (Objects, though which of several is not said: "not the red one".)
    auto names_objects = [&](std::size_t b, std::size_t end) {
      Resolved wrong;
      Issue issue;
      return ResolveObjects(b, end, &wrong, &issue) ||
             (issue.kind == Issue::Kind::kQuestion && !issue.question.candidates.empty());
    };
    if (Is(p, {"not"})) {
      for (std::size_t c = p + 1; c < e; ++c) {
        if (!(Sep(c) && (t_[c].text == "," || t_[c].text == ":"))) continue;
        if (c > p + 1 && names_objects(p + 1, c)) return {c + 1, e};
        break;
      }
    }
    for (std::size_t c = e; c-- > p + 1;) {
      if (!(Sep(c) && t_[c].text == ",") || !Is(c + 1, {"not"}) || c + 2 >= e) continue;
      if (names_objects(c + 2, e) && !ReadsAsPlace(c + 1, e)) return {p, c};
    }
    return {p, e};
  }

  // ---- Needs and statements ---------------------------------------------------------------------

  // The objects on the table that meet a need (categories or tags: "drink"; "fruit", "snack"),
  // the one nearest the user first.
  std::vector<std::string> Meeting(const std::vector<std::string>& kinds) const {
    std::vector<const Object*> found;
    for (const Object& o : scene_.objects) {
      for (const std::string& kind : kinds) {
        const bool tagged = std::find(o.tags.begin(), o.tags.end(), kind) != o.tags.end();
        if ((o.HasCategory(kind) || tagged) &&
            std::find(found.begin(), found.end(), &o) == found.end()) {
          found.push_back(&o);
        }
      }
    }
    std::stable_sort(found.begin(), found.end(), [](const Object* a, const Object* b) {
      return a->FootprintCentroid().x() < b->FootprintCentroid().x();
    });
    std::vector<std::string> ids;
    for (const Object* o : found) ids.push_back(o->id);
    return ids;
  }

  // "I'm thirsty", "I am so hungry", "we're starving": one object that meets the need, given to
  // the user. When the command goes on ("I'm hungry, can I have something to eat?"), the need is
  // only the reason for what follows.
  std::optional<ClauseResult> Need(std::size_t p, std::size_t e) {
    if (!Is(p, {"i", "we"})) return std::nullopt;
    std::size_t at = p + 1;
    if (!Is(at, {"am", "are", "feel", "was", "get", "m", "re"})) return std::nullopt;
    ++at;
    while (Is(at, {"so", "really", "very", "quite", "a", "bit", "little", "kind", "of", "pretty",
                   "feeling", "getting", "rather", "super", "kinda", "somewhat", "just"})) {
      ++at;
    }
    const auto end = lex_.Needs().LongestAt(t_, at);
    if (!end || *end != e) return std::nullopt;
    ClauseResult out;
    std::size_t rest = e;
    while (rest < t_.size() && Sep(rest)) ++rest;
    if (rest < t_.size()) return out;  // the reason for the request that follows
    const std::vector<std::string>& kinds = lex_.NeedOf(Words(at, *end));
    const std::vector<std::string> ids = Meeting(kinds);
    if (ids.empty()) {
      return Refuse(Refusal::kMissingObject,
                    "there is no " + Alternatives(kinds) + " on the table");
    }
    CFrame f;
    f.action = Action::kGive;
    f.to_user = true;
    f.objects = {ids.front()};
    f.said = Said(p, e);
    RebuildGoals(f);
    out.frames.push_back(f);
    Note({"taking '" + Said(p, e) + "' as a wish for " + ids.front()});
    return out;
  }

  // Statements about objects: "the banana and the peach are lying around" points at them; "the
  // plum shouldn't be on the plate" is a place it must leave; "the mug should be on the plate",
  // "the apple belongs in the bowl" a place it must have.
  std::optional<ClauseResult> Statement(std::size_t p, std::size_t e) {
    for (std::size_t k = p + 1; k < e; ++k) {
      if (!Is(k, {"is", "are", "should", "must", "needs", "need", "belongs", "belong", "ought"}))
        continue;
      Resolved objects;
      Issue issue;
      if (!ResolveObjects(p, k, &objects, &issue)) continue;
      std::size_t at = k;
      bool should = false;
      bool negated = false;
      if (Is(at, {"should", "must"})) {
        should = true;
        ++at;
      } else if (Is(at, {"needs", "need", "ought"}) && Is(at + 1, {"to"})) {
        should = true;
        at += 2;
      } else if (Is(at, {"belongs", "belong"})) {
        should = true;
        ++at;
      } else {
        ++at;  // "is", "are"
      }
      if (Is(at, {"not", "never"})) {
        negated = true;
        ++at;
      }
      if (should && Is(at, {"be", "go", "sit", "stay", "stand", "live"})) ++at;
      if (at >= e) continue;
      if (!should) {
        // "X is/are ...": a description, unless a verb follows ("the apple is to be moved").
        if (lex_.VerbAt(t_, at) && !StartsLocation(at, e) &&
            !Is(at, {"lying", "sitting", "standing", "left", "still"})) {
          continue;
        }
        ClauseResult out;
        out.pointed = objects.ids;
        Note(objects.notes);
        return out;
      }
      CFrame f;
      Issue place_issue;
      if (!ReadPlace(Action::kPlace, objects, at, e, &f, &place_issue) || f.destination.empty()) {
        if (place_issue.kind == Issue::Kind::kRefusal || place_issue.kind == Issue::Kind::kQuestion) {
          ClauseResult out;
          out.issue = place_issue;
          return out;
        }
        continue;
      }
      f.objects = objects.ids;
      f.said = Said(p, e);
      Note(objects.notes);
      ClauseResult out;
      if (negated) {
        // Not there: it leaves, unless a later clause says where it goes instead.
        out.prohibition = true;
        out.must_leave = true;
      } else {
        FinishFrame(f);
      }
      out.frames.push_back(f);
      return out;
    }
    return std::nullopt;
  }

  // "the two mugs" (all of them, and there must be two), "two of the apples", "three apples"
  // (that many of them, the first in the scene's order).
  std::optional<bool> Counted(std::size_t b, std::size_t e, Resolved* out, Issue* issue,
                              const std::vector<std::string>& exclude) {
    const bool definite = Is(b, {"the", "these", "those", "my", "your", "all"});
    const std::size_t at = definite ? b + 1 : b;
    if (at >= e) return std::nullopt;
    int n = 0;
    if (IsNumber(t_[at].text)) {
      n = std::atoi(t_[at].text.c_str());
    } else if (const auto word = NumberWord(t_[at].text)) {
      n = *word;
    }
    if (n < 2 || at + 1 >= e) return std::nullopt;
    std::size_t rest = at + 1;
    const bool partitive = Is(rest, {"of"});
    if (partitive) ++rest;
    if (rest >= e) return std::nullopt;
    Resolved group;
    Issue found;
    if (!ResolveObjects(rest, e, &group, &found, exclude)) {
      *issue = found;
      return false;
    }
    const int count = static_cast<int>(group.ids.size());
    if (count < n) {
      issue->kind = Issue::Kind::kRefusal;
      issue->refusal = Refusal::kMissingObject;
      issue->reason = "there " + std::string(count == 1 ? "is" : "are") + " only " +
                      std::to_string(count) + " of " + Said(rest, e) + " on the table (" +
                      Names(group.ids) + "), not " + std::to_string(n);
      return false;
    }
    if (definite && !partitive && count > n) {
      // "the two apples" with three: which two?
      issue->kind = Issue::Kind::kQuestion;
      issue->question.phrase = Said(b, e);
      issue->question.candidates = group.ids;
      issue->question.text = "Which " + std::to_string(n) + " do you mean by '" + Said(b, e) +
                             "': " + Alternatives(group.ids) + "?";
      return false;
    }
    group.ids.resize(static_cast<std::size_t>(n));
    group.group = true;
    *out = group;
    return true;
  }

  // ---- Objects and places ---------------------------------------------------------------------

  bool ResolveObjects(std::size_t b, std::size_t e, Resolved* out, Issue* issue,
                      const std::vector<std::string>& exclude = {}) {
    std::string key = std::to_string(b) + ":" + std::to_string(e) + ":" +
                      std::to_string(generation_) + (collective_ ? ":c:" : ":s:") + it_;
    for (const std::string& id : exclude) key += "|" + id;
    if (const auto hit = resolved_.find(key); hit != resolved_.end()) {
      *out = hit->second.resolved;
      if (!hit->second.ok) *issue = hit->second.issue;
      return hit->second.ok;
    }
    Issue found;
    const bool ok = ResolveObjectsAnew(b, e, out, &found, exclude);
    if (!ok) *issue = found;
    resolved_.emplace(std::move(key), Memo{ok, *out, found});
    return ok;
  }

  bool ResolveObjectsAnew(std::size_t b, std::size_t e, Resolved* out, Issue* issue,
                          const std::vector<std::string>& exclude) {
    while (b < e && (Sep(b) || Is(b, {"up", "me", "us"}))) ++b;
    while (e > b && (Sep(e - 1) || Is(e - 1, {"up", "down", "over", "away", "aside", "off",
                                              "around", "out", "too", "also", "again"}))) {
      --e;
    }
    // "the fruit that", "the mug which is": the phrase goes on.
    if (b >= e || (e - 1 > b && Is(e - 1, {"that", "which", "who", "whose", "is", "are", "was",
                                         "the", "a", "an", "of", "to", "on", "in", "at", "with",
                                         "from", "by", "for", "and", "or", "but", "then", "into",
                                         "onto", "inside", "between", "beside", "behind", "near",
                                         "next", "than", "as"})) ||
        (e - 1 == b && !Is(b, {"that", "this"}) && Is(b, {"which", "who", "the", "a", "an"}))) {
      issue->kind = Issue::Kind::kUnknown;
      return false;
    }
    const std::string key = Words(b, e);
    // (Answers bound to phrases are rare: the key is only read when there are some.)
    if (const auto bound = bindings_.empty() ? bindings_.end() : bindings_.find(Key(key));
        bound != bindings_.end()) {
      out->ids = bound->second;
      out->group = out->ids.size() > 1;
      return true;
    }
    // The table and fixtures are not things it moves.
    std::string bare = key;
    for (const char* article : {"the ", "this ", "that ", "a ", "your ", "my "}) {
      if (bare.rfind(article, 0) == 0) bare = bare.substr(std::string(article).size());
    }
    if (lex_.Fixtures().Contains(bare) && lex_.ClassesNamed(bare).empty()) {
      issue->kind = Issue::Kind::kRefusal;
      issue->refusal = Refusal::kNotMovable;
      issue->reason = (bare == "me" || bare == "myself" ? std::string("you are")
                                                        : "the " + bare + " is") +
                      " not something I can move: I move the objects on the table";
      return false;
    }
    // "the two mugs", "two of the apples", "three apples": a number of them.
    if (auto counted = Counted(b, e, out, issue, exclude)) return *counted;
    // "the apple that isn't red", "the mug which is not blue": those of another colour.
    if (e >= b + 5 && Is(e - 4, {"that", "which"}) && Is(e - 3, {"is", "are"}) &&
        Is(e - 2, {"not"})) {
      if (const auto colour = lex_.ColorNamed(t_[e - 1].text)) {
        Resolved head;
        Issue head_issue;
        std::vector<std::string> candidates;
        if (ResolveObjects(b, e - 4, &head, &head_issue, exclude)) {
          candidates = head.ids;
        } else if (head_issue.kind == Issue::Kind::kQuestion) {
          candidates = head_issue.question.candidates;
        }
        std::erase_if(candidates, [&](const std::string& id) {
          const Object* o = Find(scene_, id);
          return !o || o->color == *colour;
        });
        if (candidates.size() == 1 || (!candidates.empty() && head.group)) {
          out->ids = candidates;
          out->group = candidates.size() > 1;
          return true;
        }
        if (candidates.size() > 1) {
          issue->kind = Issue::Kind::kQuestion;
          issue->question.phrase = Said(b, e);
          issue->question.candidates = candidates;
          issue->question.text = "Which one do you mean by '" + Said(b, e) + "': " +
                                 Alternatives(candidates) + "?";
          return false;
        }
      }
    }
    // "something to eat", "a drink": one thing that meets the need.
    if (const std::vector<std::string>& kinds = lex_.NeedOf(bare); !kinds.empty()) {
      std::vector<std::string> ids = Meeting(kinds);
      std::erase_if(ids, [&](const std::string& id) {
        return std::find(exclude.begin(), exclude.end(), id) != exclude.end();
      });
      if (ids.empty()) {
        issue->kind = Issue::Kind::kRefusal;
        issue->refusal = Refusal::kMissingObject;
        issue->reason = "there is no " + Alternatives(kinds) + " on the table";
        return false;
      }
      out->ids = {ids.front()};
      return true;
    }
    Referents referents(scene_, &local_, lex_);
    referents.set_it(it_);
    referents.set_collective(collective_);
    referents.set_cache(&referent_cache_);
    // "the rest of the fruit", "the other apple", "the remaining ones": not those said before.
    if (const std::vector<std::string> said = SaidBefore(b, e); !said.empty()) {
      std::vector<std::string> without = exclude;
      without.insert(without.end(), said.begin(), said.end());
      referents.set_exclude(without);
      if (OrError<Resolved> outcome = referents.TryResolve(text_, t_, b, e);
          std::holds_alternative<Resolved>(outcome)) {
        Resolved& r = std::get<Resolved>(outcome);
        std::vector<std::string> kept = r.ids;
        std::erase_if(kept, [&](const std::string& id) {
          return std::find(said.begin(), said.end(), id) != said.end();
        });
        if (!kept.empty()) {
          r.ids = kept;
          r.group = r.group && kept.size() > 1;
          *out = r;
          return true;
        }
      }
    }
    // "the green one" after "the red apple": one of the apples.
    // (The object of the clause before comes first: "the green apple on the plate, then the red
    // one in the mug" — parallel roles.)
    std::vector<std::string> antecedents;
    if (previous_ && !previous_->objects.empty()) antecedents.push_back(previous_->objects.back());
    if (!previous_ && !local_.last_moved.empty()) antecedents.push_back(local_.last_moved);
    antecedents.push_back(it_);
    antecedents.push_back(LastPlace());
    for (const std::string& of : OneAntecedents(t_, b, e, antecedents)) {
      referents.set_exclude(NotOfClass(of, exclude));
      if (OrError<Resolved> outcome = referents.TryResolve(text_, t_, b, e);
          std::holds_alternative<Resolved>(outcome) && !std::get<Resolved>(outcome).ids.empty()) {
        *out = std::get<Resolved>(std::move(outcome));
        return true;
      }
    }
    referents.set_exclude(exclude);
    OrError<Resolved> outcome = referents.TryResolve(text_, t_, b, e);
    if (auto* resolved = std::get_if<Resolved>(&outcome)) {
      *out = std::move(*resolved);
      return !out->ids.empty();
    }
    {
      const ReferenceError& error = std::get<ReferenceError>(outcome);
      switch (error.kind()) {
        case ReferenceError::Kind::kMissing:
          issue->kind = Issue::Kind::kRefusal;
          issue->refusal = Refusal::kMissingObject;
          issue->reason = error.message();
          break;
        case ReferenceError::Kind::kAmbiguous:
          issue->kind = Issue::Kind::kQuestion;
          issue->question.phrase = Said(b, e);
          issue->question.candidates = error.candidates();
          issue->question.text = "Which one do you mean by '" + Said(b, e) + "': " +
                                 Alternatives(error.candidates()) + "?";
          break;
        case ReferenceError::Kind::kNoContext:
          issue->kind = Issue::Kind::kQuestion;
          issue->question.phrase = Said(b, e);
          issue->question.text = "Which object do you mean by '" + Said(b, e) + "'?";
          break;
        case ReferenceError::Kind::kUnknown:
          issue->kind = Issue::Kind::kUnknown;
          issue->reason = error.message();
          break;
      }
      return false;
    }
  }

  // "the right one", "the big ones", "the green one": a noun left out, said before. The objects
  // whose class may be it, from `antecedents` in order: those of a class with several objects in
  // the scene. Empty when the phrase has no modifier before "one".
  std::vector<std::string> OneAntecedents(const Tokens& t, std::size_t b, std::size_t e,
                                          const std::vector<std::string>& antecedents) const {
    auto is = [&](std::size_t i, std::initializer_list<std::string_view> words) {
      return i < t.size() && !t[i].separator &&
             std::find(words.begin(), words.end(), t[i].text) != words.end();
    };
    bool one = false;
    for (std::size_t i = b + 1; i < e; ++i) {
      if (is(i, {"one", "ones"}) && !t[i - 1].separator &&
          !is(i - 1, {"the", "a", "that", "this", "which", "other", "another", "each", "every",
                      "any", "some", "no", "and", "or", "only", "just"}))
        one = true;
    }
    std::vector<std::string> out;
    if (!one) return out;
    for (const std::string& id : antecedents) {
      const Object* o = id.empty() ? nullptr : Find(scene_, id);  // the held one too
      if (!o) continue;
      const auto n = std::count_if(scene_.objects.begin(), scene_.objects.end(),
                                   [&](const Object& x) { return x.class_id == o->class_id; }) +
                     (scene_.held && scene_.held->class_id == o->class_id ? 1 : 0);
      if (n > 1 && std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
    }
    return out;
  }
  // `exclude` and every object not of `of`'s class.
  std::vector<std::string> NotOfClass(const std::string& of, std::vector<std::string> exclude) const {
    const Object* o = Find(scene_, of);
    for (const Object& x : scene_.objects) {
      if (!o || x.class_id != o->class_id) exclude.push_back(x.id);
    }
    return exclude;
  }
  // The object the last place said was about ("in the left bowl": bowl_1), or "".
  std::string LastPlace() const {
    for (const Constraint& c : local_.last_destination) {
      if (!c.reference.empty() && !c.negated) return c.reference.front();
    }
    return "";
  }

  // Whether a place asks for what cannot be: on or in two different objects at once, or both
  // left and right (front and behind) of the same one — a sign the words were split wrongly
  // ("the mug to the right of the plate and the bowl to its left").
  static bool Contradictory(const std::vector<Constraint>& destination) {
    std::string first;
    for (const Constraint& c : destination) {
      if (c.negated || !constraints::SetsHeight(c.relation) || c.reference.empty()) continue;
      if (first.empty()) {
        first = c.reference.front();
      } else if (c.reference.front() != first) {
        return true;
      }
    }
    auto opposite = [](Relation a, Relation b) {
      return (a == Relation::kLeftOf && b == Relation::kRightOf) ||
             (a == Relation::kInFrontOf && b == Relation::kBehind);
    };
    for (const Constraint& a : destination) {
      for (const Constraint& b : destination) {
        if (a.negated || b.negated || !opposite(a.relation, b.relation) || a.frame != b.frame)
          continue;
        for (const std::string& id : a.reference) {
          if (std::find(b.reference.begin(), b.reference.end(), id) != b.reference.end())
            return true;
        }
      }
    }
    return false;
  }

  // Whether tokens [b, e) start a relative motion: "closer to me", "further back", "a bit to the
  // left", "10 cm to the right".
  bool StartsMotion(std::size_t b, std::size_t e) const {
    if (b >= e) return false;
    if (Is(b, {"closer", "nearer", "further", "farther"}) &&
        Is(b + 1, {"to", "from", "away", "back", "forward", "left", "right"}))
      return true;
    if (const auto end = lex_.QuantityPhrases().LongestAt(t_, b); end && *end < e) return true;
    return b + 1 < e && IsNumber(t_[b].text) && UnitMetres(t_[b + 1].text, 1.0).has_value();
  }

  // Whether token i is a word of the name of every object in `objects` ("block" after "the
  // wood" that named the wood block).
  bool ContinuesName(const Resolved& objects, std::size_t i) const {
    if (i >= t_.size() || Sep(i) || objects.ids.empty()) return false;
    for (const std::string& id : objects.ids) {
      const Object* o = scene_.Find(id);
      if (!o) return false;
      const std::string name = " " + scene::Lowercase(o->name) + " ";
      if (name.find(" " + t_[i].text + " ") == std::string::npos) return false;
    }
    return true;
  }

  // The objects a phrase of the others means to leave out ("the rest of the fruit", "the other
  // apple", "the remaining ones"): those this command moved before it, or else those the last
  // command of the session moved. Empty when the phrase says no "other".
  std::vector<std::string> SaidBefore(std::size_t b, std::size_t e) const {
    bool others = false;
    for (std::size_t i = b; i < e; ++i) {
      if (Is(i, {"other", "others", "rest", "remaining"}) && !Is(i - 1, {"each", "one"})) others = true;
    }
    if (!others) return {};
    std::vector<std::string> said;
    for (const CFrame& f : frames_) said.insert(said.end(), f.objects.begin(), f.objects.end());
    if (said.empty()) said = local_.last_group;
    if (said.empty() && !local_.last_moved.empty()) said = {local_.last_moved};
    return said;
  }

  // The object phrase then the place: the shortest object phrase that leaves a place the grammar
  // reads; with no place read, the whole as the object.
  ClauseResult ObjectAndPlace(Action action, std::size_t at, std::size_t e, bool allow_none) {
    ClauseResult best;
    bool to_user = false;
    // Moving "the fruit" somewhere moves all of it; only a hand that holds one asks which.
    std::optional<Collectively> collectively;
    // ("give me the fruit" asks which: a person handed something wants a piece).
    if (action != Action::kPick && action != Action::kShow && action != Action::kGive)
      collectively.emplace(&collective_);
    // "give me X", "hand us X", "fetch me X".
    if ((action == Action::kGive || action == Action::kPick) && Is(at, {"me", "us"})) {
      to_user = true;
      ++at;
      if (action == Action::kPick) action = Action::kGive;  // "get me the apple"
    } else if (action == Action::kGive && Is(at, {"to", "over"})) {
      // "give to me the pear", "pass over to me the salt": the recipient said first.
      if (const auto end = lex_.HereWords().LongestAt(t_, at); end && *end < e && !Sep(*end)) {
        to_user = true;
        at = *end;
      }
    }
    if (at >= e) {
      if (action == Action::kRelease) {
        CFrame f;
        f.action = Action::kRelease;
        f.said = Said(at, e);
        best.frames.push_back(f);
        return best;
      }
      best.issue.kind = Issue::Kind::kQuestion;
      best.issue.question.text = "What should I " +
                                 std::string(action == Action::kGive ? "give you" : "move") + "?";
      return best;
    }
    auto better = [&](const Issue& issue) {
      if (issue.Rank() > best.issue.Rank()) best.issue = issue;
    };
    // "the lemon, put inside the blue mug": a place and no object is a place for "it".
    if ((action == Action::kPlace || action == Action::kRelease) &&
        Is(at, {"in", "inside", "into", "on", "onto", "next", "beside", "behind", "near"})) {
      Referents referents(scene_, &local_, lex_);
      referents.set_it(it_);
      try {
        const Resolved it = referents.Resolve("it");
        CFrame f;
        Issue issue;
        if (it.ids.size() == 1 && ReadPlace(action, it, at, e, &f, &issue)) {
          if (f.objects.empty()) f.objects = it.ids;
          f.said = Said(at, e);
          FinishFrame(f);
          best.frames = {f};
          return best;
        }
      } catch (const ReferenceError&) {
      }
    }
    // "all the fruit on the plate except the banana": the exception is among the objects.
    if (auto excepted = ExceptObjects(action, at, e, allow_none)) return *excepted;
    // A pick takes an object, not a place: "pick up an object right to the banana" is the object
    // to the right of the banana. (Only a place that names nothing else makes it a move: "take
    // the apple to the bowl".)
    if (action == Action::kPick && !to_user) {
      Resolved whole;
      Issue issue;
      if (ResolveObjects(at, e, &whole, &issue)) {
        CFrame f;
        f.action = Action::kPick;
        f.objects = whole.ids;
        f.said = Said(at, e);
        Note(whole.notes);
        best.frames = {f};
        return best;
      }
      // "pick up the fruit in the bowl" with two there: which of those two.
      if (issue.kind == Issue::Kind::kQuestion && !issue.question.candidates.empty() &&
          Described(at, e)) {
        best.issue = issue;
        return best;
      }
    }
    for (std::size_t split = at + 1; split < e; ++split) {
      if (Sep(split - 1) && split - 1 == at) continue;
      if (CannotEndNounPhrase(t_[split - 1].text)) continue;
      // "the apple closest | to the plate": the comparison takes its complement.
      if (Is(split - 1, {"closest", "nearest", "farthest", "furthest", "closer", "nearer",
                         "further", "farther", "similar", "next", "same"}) &&
          Is(split, {"to", "from", "as"})) {
        continue;
      }
      // "the fruit that is on the plate": a relative clause goes on describing the object.
      if (Is(split, {"that", "which", "who"}) && Is(split + 1, {"is", "are", "was", "were", "sits",
                                                               "stands", "lies", "sit", "stand"}))
        continue;
      // "the one in the middle", "the ones on the left": "the one" wants what follows.
      if (!bare_one_ && split == at + 2 && Is(at, {"the"}) && Is(at + 1, {"one", "ones"})) continue;
      // "the red | one in the mug": "one" ends the noun phrase, unless it counts ("one cm").
      if (Is(split, {"one", "ones"}) &&
          !(split + 1 < e && !Is(split + 1, {"in"}) && UnitMetres(t_[split + 1].text, 1.0)))
        continue;
      Resolved objects;
      Issue object_issue;
      bool resolved = ResolveObjects(at, split, &objects, &object_issue);
      // "take the apple off the plate" with three apples: the one on the plate.
      if (!resolved && object_issue.kind == Issue::Kind::kQuestion) {
        if (auto narrowed = OnTheSource(object_issue.question.candidates, split, e)) {
          objects = *narrowed;
          resolved = true;
        }
      }
      // "take everything off the pudding box": everything that is on it.
      if (resolved && objects.ids.size() > 1 &&
          (Is(at, {"everything", "all"}) || (Is(at, {"all"}) && Is(split - 1, {"things", "objects"})))) {
        if (auto narrowed = OnTheSource(objects.ids, split, e, true)) objects = *narrowed;
      }
      if (!resolved) {
        // "move the can closer to me" with three cans: which can, not the can closer to me.
        if (object_issue.kind == Issue::Kind::kQuestion && action == Action::kPlace &&
            StartsMotion(split, e)) {
          best.issue = object_issue;
          return best;
        }
        // "put the yellow one on the plate": the object's issue is the clause's when the rest
        // is a place; otherwise the object phrase is longer.
        if (object_issue.kind != Issue::Kind::kUnknown &&
            (object_issue.refusal == Refusal::kNotMovable || ReadsAsPlace(split, e) ||
             (object_issue.refusal == Refusal::kMissingObject &&
              Is(split, {"under", "underneath", "below", "beneath", "above", "over", "on", "in",
                         "into", "onto", "next", "to", "behind", "near", "beside", "by"})))) {
          better(object_issue);
        }
        continue;
      }
      // "the wood | block a little to the left": the name goes on.
      if (ContinuesName(objects, split)) continue;
      std::size_t where = split;
      while (where < e && (kLinkWords.count(t_[where].text) || Sep(where)) &&
             !StartsLocation(where, e)) {
        ++where;
      }
      if (where >= e) continue;
      CFrame f;
      Issue place_issue;
      if (!ReadPlace(action, objects, where, e, &f, &place_issue)) {
        if (place_issue.kind != Issue::Kind::kNone) better(place_issue);
        continue;
      }
      // "the fruit | on the plate in the bowl" cannot be on one and in the other: "on the
      // plate" says which fruit.
      if (Contradictory(f.destination) && split + 1 < e) continue;
      if (f.objects.empty()) f.objects = objects.ids;
      f.said = Said(at, e);
      f.to_user = f.to_user || to_user;
      Note(objects.notes);
      FinishFrame(f);
      best.frames = {f};
      best.issue = {};
      return best;
    }
    // The whole as the object, with no place said.
    Resolved objects;
    Issue issue;
    if (!ResolveObjects(at, e, &objects, &issue)) {
      // "put the one in the bowl": "the one" alone after all, when nothing longer reads.
      if (!bare_one_ && Is(at, {"the"}) && Is(at + 1, {"one", "ones"})) {
        bare_one_ = true;
        ClauseResult again = ObjectAndPlace(action, at, e, allow_none);
        bare_one_ = false;
        if (again.ok()) return again;
      }
      better(issue);
      if (best.issue.kind == Issue::Kind::kNone || best.issue.kind == Issue::Kind::kUnknown) {
        if (best.issue.kind == Issue::Kind::kNone) best.issue = issue;
      }
      return best;
    }
    if (!allow_none) return best;
    // "put the tool next to the pear" with three tools: which tool goes next to the pear, not
    // the tool that is next to it moved somewhere.
    if (action == Action::kPlace && !to_user && !objects.inner.empty() &&
        best.issue.kind == Issue::Kind::kQuestion)
      return best;
    CFrame f;
    f.action = action;
    f.objects = objects.ids;
    f.to_user = to_user || action == Action::kGive;
    f.said = Said(at, e);
    Note(objects.notes);
    if (action == Action::kPlace && !f.to_user && f.objects.size() >= 1) {
      // "move the banana": somewhere else, a little away from where it is.
      for (const std::string& id : f.objects) {
        if (const Object* o = scene_.Find(id)) {
          f.goals.push_back(
              {id, {Constraint::At(o->FootprintCentroid(), kElsewhere).Not()}, false, {}});
        }
      }
    }
    FinishFrame(f);
    best.frames = {f};
    best.issue = {};
    return best;
  }

  // A clause ending in an exception that names some of its objects ("put all the fruit on the
  // plate except the banana", "the boxes to the left, but not the cracker box"): the clause
  // before it, without them.
  std::optional<ClauseResult> ExceptObjects(Action action, std::size_t at, std::size_t e,
                                            bool allow_none) {
    for (std::size_t x = at + 2; x < e; ++x) {
      const auto end = lex_.Exceptions().LongestAt(t_, x);
      if (!end || *end >= e) continue;
      std::size_t b = *end;
      if (Is(b, {"for"})) ++b;
      Resolved excluded;
      Issue ignored;
      if (!ResolveObjects(b, e, &excluded, &ignored)) continue;
      std::size_t before = x;
      while (before > at && (Sep(before - 1) || Is(before - 1, {"but", "and"}))) --before;
      ClauseResult r = ObjectAndPlace(action, at, before, allow_none);
      if (!r.ok()) continue;
      bool all_among = true;
      for (const std::string& id : excluded.ids) {
        bool found = false;
        for (const CFrame& f : r.frames)
          found = found || std::find(f.objects.begin(), f.objects.end(), id) != f.objects.end();
        all_among = all_among && found;
      }
      // "a piece of fruit, anything but the banana": one of the others.
      if (r.frames.size() == 1 && Is(at, {"a", "an", "any", "some", "one"})) {
        Resolved other;
        Issue unused;
        if (ResolveObjects(at, before, &other, &unused, excluded.ids) && !other.ids.empty()) {
          CFrame& f = r.frames.front();
          f.objects = {other.ids.front()};
          RebuildGoals(f);
          return r;
        }
      }
      if (!all_among) continue;
      for (CFrame& f : r.frames) {
        auto out = [&](const std::string& id) {
          return std::find(excluded.ids.begin(), excluded.ids.end(), id) != excluded.ids.end();
        };
        std::erase_if(f.objects, out);
        std::erase_if(f.goals, [&](const GoalItem& g) { return out(g.object); });
      }
      std::erase_if(r.frames, [](const CFrame& f) { return f.objects.empty(); });
      if (r.frames.empty()) continue;
      return r;
    }
    return std::nullopt;
  }

  // The location grammar's options: its noun phrases read as the command's do (pronouns, the
  // discourse, superlatives, typos with a note).
  PhraseOptions PlaceOptions() {
    PhraseOptions options;
    options.lexicon = &lex_;
    options.lookups = &referent_cache_.lookups();
    // "next to the plate, not on it": a pronoun after a reference of the same place is that one.
    auto said = std::make_shared<std::string>();
    options.resolve = [this, said](std::string_view phrase,
                                   const std::vector<std::string>& exclude)
        -> OrError<ReferenceMatch> {
      auto match_of = [&](const Resolved& r) {
        Note(r.notes);
        if (r.ids.size() == 1) *said = r.ids.front();
        ReferenceMatch match;
        match.ids = r.ids;
        match.group = r.group;
        match.phrase = std::string(phrase);
        return match;
      };
      // The answer to the question this command asked: "the plate" → the left one.
      if (const auto bound = bindings_.empty() ? bindings_.end() : bindings_.find(Key(phrase));
          bound != bindings_.end()) {
        ReferenceMatch match;
        match.ids = bound->second;
        match.group = match.ids.size() > 1;
        match.phrase = std::string(phrase);
        return match;
      }
      Referents referents(scene_, &local_, lex_);
      referents.set_it(it_);
      // "(the lemon in the bowl on the left) and the orange in the other one": the other of the
      // place said before, not of the object being placed.
      const auto kind = lex_.PronounKind(phrase);
      if (kind && (*kind == "other" || *kind == "others")) {
        for (const Constraint& c : local_.last_destination) {
          if (!c.reference.empty() && !c.negated) referents.set_it(c.reference.front());
        }
      }
      if (kind && *kind == "one" && !said->empty()) referents.set_it(*said);
      if (kind && *kind == "one" && said->empty() && it_.empty() && !place_seed_.empty())
        referents.set_it(place_seed_);
      referents.set_collective(collective_);
      referents.set_cache(&referent_cache_);
      // "the blue one" said of the red mug's place: one of the mugs; "the right one" after
      // "the left bowl": one of the bowls.
      // "put the apple in the closest bowl": the bowl closest to the apple.
      if (!exclude.empty()) referents.set_nearest_to(exclude.front());
      const Tokens words =
          phrase.find("one") == std::string_view::npos ? Tokens{} : Tokenize(phrase);
      std::vector<std::string> antecedents = exclude;
      antecedents.push_back(LastPlace());
      for (const std::string& of : OneAntecedents(words, 0, words.size(), antecedents)) {
        referents.set_exclude(NotOfClass(of, exclude));
        const OrError<Resolved> r = referents.TryResolve(phrase);
        if (const auto* found = std::get_if<Resolved>(&r); found && !found->ids.empty())
          return match_of(*found);
      }
      // "move the apple to the other plate": not the one it stands on.
      if (const std::size_t other = (" " + std::string(phrase) + " ").find(" other ");
          !kind && other != std::string::npos) {
        std::vector<std::string> without = exclude;
        for (const std::string& id : exclude) {
          if (std::string support = SupportOf(id); !support.empty()) without.push_back(support);
        }
        std::string plain(phrase);
        plain.erase(other, 6);  // "other "
        referents.set_exclude(without);
        const OrError<Resolved> r = referents.TryResolve(plain);
        if (const auto* found = std::get_if<Resolved>(&r);
            found && found->ids.size() == 1 && without.size() > exclude.size())
          return match_of(*found);
      }
      referents.set_exclude(exclude);
      const OrError<Resolved> r = referents.TryResolve(phrase);
      if (const auto* error = std::get_if<ReferenceError>(&r)) return *error;
      return match_of(std::get<Resolved>(r));
    };
    return options;
  }

  // The location grammar on `said` for `object`, with the command's references
  // (PlaceOptions), remembered for the parse: the grammar tries the same places under many
  // readings of one command. Throws what ParsePlacementPhrase throws.
  constraints::ConstraintSet ParsePlace(const std::string& said, const std::string& object) {
    const PlaceMemo& memo = Place(said, object);
    if (memo.error) std::rethrow_exception(memo.error);
    return *memo.set;
  }

  struct PlaceMemo;
  // ParsePlace's answer without a throw: the place, or its error and, for a plain one (words the
  // grammar cannot read, not a reference, an off-table place or a non-container), its message.
  // Most places the readings try are of that kind; rethrowing each costs more than reading it.
  const PlaceMemo& Place(const std::string& said, const std::string& object) {
    // Each part with its length: what a person says may hold any byte, the separator too.
    std::string key;
    for (const std::string& part : {said, object, std::to_string(generation_), it_, place_seed_})
      key += std::to_string(part.size()) + ":" + part;
    if (collective_) key += "c";
    auto hit = places_.find(key);
    if (hit == places_.end()) {
      PlaceMemo memo;
      try {
        auto outcome = ReadPlacementPhrase(said, scene_, object, PlaceOptions());
        if (auto* unread = std::get_if<PhraseError>(&outcome)) {
          memo.plain_error = unread->message();
          memo.error = std::make_exception_ptr(std::move(*unread));
        } else {
          memo.set = std::get<constraints::ConstraintSet>(std::move(outcome));
        }
      } catch (const OffTableError&) {
        memo.error = std::current_exception();
      } catch (const NotAContainerError&) {
        memo.error = std::current_exception();
      } catch (const ReferenceError&) {
        memo.error = std::current_exception();
      } catch (const scene::InputError& e) {
        memo.error = std::current_exception();
        memo.plain_error = e.message();
      }
      hit = places_.emplace(key, std::move(memo)).first;
    }
    return hit->second;
  }

  // Whether tokens [b, e) read as a place (for some object): link words, then the location
  // grammar or a form of ReadPlace.
  bool ReadsAsPlace(std::size_t b, std::size_t e) {
    while (b < e && (kLinkWords.count(t_[b].text) || Sep(b)) && !StartsLocation(b, e)) ++b;
    if (b >= e) return false;
    if (lex_.HereWords().LongestAt(t_, b)) return true;
    const std::string words = Words(b, e);
    if (words == "there" || words == "over there" || words == "right there") return true;
    // "back (where it was)", "down", "where it was": places ReadPlace reads itself.
    if (words == "back" || words.rfind("back ", 0) == 0 || words == "down" ||
        words.rfind("where it", 0) == 0 || words.rfind("where they", 0) == 0)
      return true;
    const PlaceMemo& memo = Place(Said(b, e), "__described_object__");
    if (!memo.error) return true;
    if (memo.plain_error) return false;
    try {
      std::rethrow_exception(memo.error);
    } catch (const OffTableError&) {
      return true;
    } catch (const NotAContainerError&) {
      return true;
    } catch (const scene::InputError&) {
      return false;
    }
  }

  // The place for `objects` in tokens [b, e): here words, "back where it was", "the same
  // place", relative motion, or the location grammar.
  bool ReadPlace(Action action, const Resolved& objects, std::size_t b, std::size_t e, CFrame* f,
                 Issue* issue) {
    f->action = action;
    std::size_t p = b;
    while (p < e && Sep(p)) ++p;
    e = TrimClosers(p, e);
    if (p >= e) return false;
    const std::string words = Words(p, e);
    const std::string& first = objects.ids.front();
    // "on the plate with the others": the place says where; the others are already there.
    for (std::size_t k = p + 1; k < e; ++k) {
      const auto end = lex_.WithWords().LongestAt(t_, k);
      if (!end || *end >= e) continue;
      bool others = false;
      for (std::size_t i = *end; i < e; ++i) others = others || Is(i, {"other", "others", "rest"});
      if (others) {
        e = k;
        while (e > p && Sep(e - 1)) --e;
        break;
      }
    }
    // "put the banana nearest the plate on it": "it" may be what the object's description named.
    struct Seed {
      std::string& slot;
      ~Seed() { slot.clear(); }
    } seed{place_seed_};
    place_seed_ = objects.inner.empty() ? "" : objects.inner.back();
    // "off the edge of the table", "over the edge": no place on the table.
    {
      std::size_t q = p;
      if (Is(q, {"down"})) ++q;
      if (action != Action::kPick && action != Action::kGive && Is(q, {"off", "over"}) &&
          (Is(q + 1, {"the"}) || Is(q + 1, {"of"}))) {
        std::size_t r = q + 1;
        if (Is(r, {"of"})) ++r;
        if (Is(r, {"the"})) ++r;
        const bool edge = Is(r, {"edge", "side", "end"});
        if (edge) ++r;
        if (edge && Is(r, {"of"})) r += Is(r + 1, {"the", "this", "our"}) ? 2 : 1;
        if ((edge && r >= e) || (Is(r, {"table", "tabletop", "desk"}) && r + 1 >= e)) {
          issue->kind = Issue::Kind::kRefusal;
          issue->refusal = Refusal::kOffTable;
          issue->reason = "'" + Said(q, e) + "' is off the table: I can only put things on it";
          return false;
        }
      }
      // "under the table": not on its top either.
      if (Is(q, {"under", "underneath", "below", "beneath"})) {
        std::size_t r = q + 1;
        if (Is(r, {"the", "this", "our", "your", "my"})) ++r;
        if (Is(r, {"table", "tabletop", "desk"}) && r + 1 >= e) {
          issue->kind = Issue::Kind::kRefusal;
          issue->refusal = Refusal::kOffTable;
          issue->reason = "'" + Said(q, e) + "' is off the table: I can only put things on it";
          return false;
        }
      }
    }
    // "put it down", "set the mug down": what the hand holds goes down anywhere.
    if (words == "down" || words == "down anywhere" || words == "down somewhere" ||
        words == "back down") {
      f->action = Action::kRelease;
      return true;
    }
    // "somewhere else", "out of the way (but not into the bowl)": away from where it is, and
    // whatever the rest says.
    if (const auto end = lex_.Elsewhere().LongestAt(t_, p); end && !Is(*end, {"from", "of"})) {
      std::size_t rest = *end;
      while (rest < e && (Sep(rest) || Is(rest, {"but", "just", "only", "though", "and"}))) ++rest;
      std::vector<Constraint> away;
      for (const std::string& id : objects.ids) {
        if (const auto from = StoodAt(id))
          away.push_back(Constraint::At(*from, kElsewhere).Not());
      }
      if (rest >= e) {
        // One object: away from where it stands; several: each has its own goal (FinishFrame).
        if (objects.ids.size() == 1) f->destination = away;
        if (objects.ids.size() > 1) {
          for (std::size_t k = 0; k < objects.ids.size() && k < away.size(); ++k)
            f->goals.push_back({objects.ids[k], {away[k]}, false, {}});
        }
        f->action = Action::kPlace;
        return !away.empty();
      }
      CFrame then;
      if (!ReadPlace(action, objects, rest, e, &then, issue)) return false;
      f->action = Action::kPlace;
      f->destination = then.destination;
      f->otherwise = then.otherwise;
      if (objects.ids.size() == 1 && !away.empty()) {
        f->destination.push_back(away.front());
        if (!f->otherwise.empty()) f->otherwise.push_back(away.front());
      }
      return !f->destination.empty();
    }
    // "out of the bowl", "off the plate", "from the bowl (to the plate)": where it is taken from.
    if (auto from = Source(objects, p, e, issue)) {
      f->source = from->first;
      const std::size_t rest = from->second;
      if (rest < e) {
        CFrame then;
        if (!ReadPlace(action, objects, rest, e, &then, issue)) return false;
        const std::string source = f->source;
        *f = then;
        f->source = source;
        return true;
      }
      if (action == Action::kPick || action == Action::kGive) return true;  // into the hand
      // "move the apple off the plate": onto the table, not on or in it.
      const Object& box = *scene_.Find(f->source);
      f->action = Action::kPlace;
      f->destination = {Constraint::Relative(box.is_container() ? Relation::kInside
                                                                : Relation::kOnTopOf,
                                             {box.id})
                            .Not()};
      return true;
    }
    if (issue->kind != Issue::Kind::kNone) return false;
    // "a bowl on each plate", "an apple in every bowl": one of its kind for each.
    if (auto each = Distributive(objects, p, e, f, issue)) return *each;
    // "together (on the left side)", "next to each other": next to one another, there.
    // "the mugs on either side of the plate": one to its left, the other to its right.
    if (objects.ids.size() == 2 && Is(p, {"on", "at", "to"}) && Is(p + 1, {"either", "each", "both"}) &&
        Is(p + 2, {"side", "sides"}) && Is(p + 3, {"of"}) && p + 4 < e) {
      Resolved middle;
      Issue found;
      if (ResolveObjects(p + 4, e, &middle, &found, objects.ids) && middle.ids.size() == 1) {
        // The one standing more to the left goes left.
        std::vector<std::string> order = objects.ids;
        auto y = [&](const std::string& id) {
          const std::optional<Eigen::Vector2d> at = StoodAt(id);
          return at ? at->y() : 0.0;
        };
        if (y(order[1]) > y(order[0])) std::swap(order[0], order[1]);
        f->action = Action::kPlace;
        f->goals = {{order[0], {Constraint::Relative(Relation::kLeftOf, middle.ids)}, false, {}},
                    {order[1], {Constraint::Relative(Relation::kRightOf, middle.ids)}, false, {}}};
        f->objects = order;
        return true;
      }
      if (found.kind != Issue::Kind::kNone && found.kind != Issue::Kind::kUnknown) {
        *issue = found;
        return false;
      }
    }
    if (const auto end = lex_.Together().LongestAt(t_, p); end && objects.ids.size() > 1) {
      std::size_t rest = *end;
      while (rest < e && (Sep(rest) || Is(rest, {"and"}))) ++rest;
      std::vector<Constraint> where;
      if (rest < e) {
        CFrame then;
        if (!ReadPlace(action, objects, rest, e, &then, issue)) return false;
        where = then.destination;
        // "… next to each other in front of me": the user's side.
        if (then.to_user && where.empty())
          where = {Constraint::InRegion(Region::kFrontSide, constraints::Frame::kUser)};
      }
      f->action = Action::kPlace;
      f->destination = where;
      f->goals = Together(objects.ids, where);
      return true;
    }
    // "where the peach was", "to where the mug stood", "in the mug's place": where another
    // object stood before it moved.
    if (auto spot = WhereOtherWas(objects, p, e, issue)) {
      f->action = Action::kPlace;
      f->destination = *spot;
      return true;
    }
    if (issue->kind != Issue::Kind::kNone) return false;
    // "with the other fruit", "together with the apples": where they are.
    if (const auto end = lex_.WithWords().LongestAt(t_, p); end && *end < e) {
      if (auto with = WithOthers(objects, *end, e, issue, &f->otherwise)) {
        f->action = Action::kPlace;
        f->destination = *with;
        return true;
      }
      if (issue->kind != Issue::Kind::kNone) return false;
    }
    // "over here", "to me", "my way".
    if (const auto end = lex_.HereWords().LongestAt(t_, p); end && *end >= e) {
      f->to_user = true;
      if (action == Action::kPlace || action == Action::kPick) f->action = Action::kGive;
      return true;
    }
    if (words == "there" || words == "over there" || words == "right there") {
      if (!local_.last_destination.empty()) {
        f->destination = local_.last_destination;
        return true;
      }
      issue->kind = Issue::Kind::kQuestion;
      issue->question.phrase = Said(p, e);
      issue->question.text = "Where should I put " + Names(objects.ids) + "? Say a place, e.g. "
                             "'to the left of the plate'.";
      return false;
    }
    // "back", "back where it was", "to where it was before", "to its place".
    static const std::vector<std::string> back_forms = {
        "back", "back where it was", "back to where it was", "where it was", "to where it was",
        "where it was before", "back where it was before", "to where it was before",
        "back to its place", "to its place", "back in its place", "back to its spot",
        "to its original place", "to its original position", "back to its original place",
        "back to its original position", "where it came from", "back where it came from",
        "back to where it came from", "back where they were", "where they were",
        "back to where they were", "to their places", "back to their places"};
    if (std::find(back_forms.begin(), back_forms.end(), words) != back_forms.end() ||
        action == Action::kReturn) {
      if (action == Action::kReturn && std::find(back_forms.begin(), back_forms.end(), words) ==
                                           back_forms.end()) {
        // "return the apple to the bowl": a place like any other.
      } else {
        f->action = Action::kReturn;
        return true;  // FinishFrame computes the goals from the discourse
      }
    }
    // "in the same place", "the same spot", "there too".
    static const std::vector<std::string> same_forms = {
        "in the same place", "the same place", "same place", "to the same place",
        "in the same spot", "the same spot", "on the same spot", "there too", "there as well",
        "in the same place as before", "at the same place", "to the same spot", "there also"};
    if (std::find(same_forms.begin(), same_forms.end(), words) != same_forms.end()) {
      if (local_.last_destination.empty()) {
        issue->kind = Issue::Kind::kQuestion;
        issue->question.phrase = Said(p, e);
        issue->question.text = "Which place do you mean by '" + Said(p, e) + "'?";
        return false;
      }
      f->destination = local_.last_destination;
      return true;
    }
    if (auto relative = RelativeMotion(first, p, e, issue)) {
      f->destination = *relative;
      return true;
    }
    if (issue->kind != Issue::Kind::kNone) return false;
    // The location grammar, for the first object (the others take the same place).
    const std::string place_said = viewpoint_.empty() ? Said(p, e) : Said(p, e) + ", " + viewpoint_;
    if (const PlaceMemo& memo = Place(place_said, first); memo.plain_error) {
      issue->kind = Issue::Kind::kUnknown;
      issue->reason = *memo.plain_error;
      return false;
    }
    try {
      const constraints::ConstraintSet set = ParsePlace(place_said, first);
      for (const std::string& id : objects.ids) {
        for (const Constraint& c : set.constraints) {
          if (std::find(c.reference.begin(), c.reference.end(), id) != c.reference.end()) {
            issue->kind = Issue::Kind::kUnknown;
            return false;  // "the apple and the pear next to the pear"
          }
        }
      }
      f->destination = set.constraints;
      PronounOfAHolder(first, p, e, f->destination);
      const std::vector<Constraint> said_place = f->destination;
      if (OnTheSameSupport(first, f->destination)) f->otherwise = said_place;
      // "put the mug down" with no place: wherever; "down on the plate" is the plate.
      const bool anywhere =
          set.constraints.size() == 1 &&
          set.constraints.front().relation == Relation::kInRegion &&
          set.constraints.front().region == Region::kAnywhere && !set.constraints.front().negated;
      if (anywhere && action == Action::kRelease) f->destination.clear();
      if (action == Action::kPick || action == Action::kRelease || action == Action::kGive) {
        // "take the apple to the plate", "drop it in the bowl", "bring the mug to the plate".
        if (!f->destination.empty()) f->action = Action::kPlace;
      }
      return true;
    } catch (const OffTableError& e) {
      issue->kind = Issue::Kind::kRefusal;
      issue->refusal = Refusal::kOffTable;
      issue->reason = e.message();
    } catch (const NotAContainerError& e) {
      issue->kind = Issue::Kind::kRefusal;
      issue->refusal = Refusal::kInfeasible;
      issue->reason = e.message();
    } catch (const ReferenceError& e) {
      Issue r;
      if (e.kind() == ReferenceError::Kind::kAmbiguous) {
        r.kind = Issue::Kind::kQuestion;
        r.question.candidates = e.candidates();
        r.question.phrase = e.phrase();
        r.question.text = "Which one do you mean by '" + e.phrase() + "': " +
                          Alternatives(e.candidates()) + "?";
      } else if (e.kind() == ReferenceError::Kind::kNoContext) {
        // "put the pear next to it" with nothing said before: next to what? (No candidates:
        // the answer may name any object of the table.)
        r.kind = Issue::Kind::kQuestion;
        r.question.phrase = e.phrase();
        r.question.text = "Which object do you mean by '" + e.phrase() + "'?";
      } else {
        // The reference named nothing of the scene: a missing thing ("next to the knife"), or
        // another reading of the words.
        Referents referents(scene_, &local_, lex_);
        try {
          (void)referents.Resolve(e.phrase());
          r.kind = Issue::Kind::kUnknown;
        } catch (const ReferenceError& inner) {
          if (inner.kind() == ReferenceError::Kind::kMissing) {
            r.kind = Issue::Kind::kRefusal;
            r.refusal = Refusal::kMissingObject;
            r.reason = inner.message();
          } else {
            r.kind = Issue::Kind::kUnknown;
            r.reason = e.message();
          }
        }
      }
      *issue = r;
    } catch (const scene::InputError& e) {
      issue->kind = Issue::Kind::kUnknown;
      issue->reason = e.message();
    }
    return false;
  }

  // Where an object stands: on the table, or where it was taken from when it is in the hand.
  std::optional<Eigen::Vector2d> StoodAt(const std::string& id) const {
    if (const Object* o = scene_.Find(id)) return o->FootprintCentroid();
    const auto it = local_.previous.find(id);
    if (it != local_.previous.end()) return it->second.centroid;
    return std::nullopt;
  }

  std::optional<std::vector<Constraint>> WhereOtherWas(const Resolved& objects, std::size_t p,
                                                       std::size_t e, Issue* issue) {
    std::size_t b = p;
    while (b < e && Is(b, {"to", "back", "into", "in", "at"})) ++b;
    std::size_t np_begin = 0, np_end = 0;
    if (Is(b, {"where"})) {
      // "where the peach was", "where the mug used to be", "where the peach stood".
      std::size_t k = e;
      if (Is(e - 1, {"was", "were", "stood", "sat", "lay", "is"})) {
        k = e - 1;
      } else if (e >= b + 4 && Is(e - 3, {"used"}) && Is(e - 2, {"to"}) && Is(e - 1, {"be"})) {
        k = e - 3;
      } else if (Is(e - 1, {"before", "earlier", "originally"}) &&
                 Is(e - 2, {"was", "were", "stood"})) {
        k = e - 2;
      }
      if (k == e) return std::nullopt;
      np_begin = b + 1;
      np_end = k;
    } else if (Is(b, {"place", "spot"}) && Is(b + 1, {"of"})) {
      np_begin = b + 2;  // "in place of the mug"
      np_end = e;
    } else {
      return std::nullopt;
    }
    if (np_begin >= np_end) return std::nullopt;
    // "put the apple back where it was": "it" is the apple, a return (ReadPlace's back forms).
    if (np_end == np_begin + 1 && Is(np_begin, {"it", "they", "them", "this", "that"}))
      return std::nullopt;
    Resolved other;
    Issue found;
    if (!ResolveObjects(np_begin, np_end, &other, &found, objects.ids)) {
      if (found.kind == Issue::Kind::kRefusal || found.kind == Issue::Kind::kQuestion) *issue = found;
      return std::nullopt;
    }
    if (other.ids.size() != 1) return std::nullopt;
    const std::string& id = other.ids.front();
    // "where it was" of the object itself is a return (ReadPlace's back forms).
    if (std::find(objects.ids.begin(), objects.ids.end(), id) != objects.ids.end())
      return std::nullopt;
    // Where it stood before it was moved, else where it stands.
    std::optional<Eigen::Vector2d> spot;
    if (const auto it = local_.previous.find(id); it != local_.previous.end()) {
      spot = it->second.centroid;
    } else {
      spot = StoodAt(id);
    }
    if (!spot) return std::nullopt;
    return std::vector<Constraint>{Constraint::At(*spot, 2.0 * kReturnTolerance)};
  }

  // "out of the bowl", "off (of) the plate", "from the bowl", "from inside the mug": the support
  // or container the objects are taken from, and where the words after it start. The objects
  // must be on or in it.
  std::optional<std::pair<std::string, std::size_t>> Source(const Resolved& objects, std::size_t p,
                                                            std::size_t e, Issue* issue) {
    const std::optional<std::size_t> start = AfterSourceWords(p);
    if (!start) return std::nullopt;
    const std::size_t b = *start;
    // The container's phrase ends where a place starts ("from the bowl to the plate").
    for (std::size_t k = e; k > b; --k) {
      if (k < e && !(StartsLocation(k, e) || Is(k, {"and", "onto", "into"}) || Sep(k))) continue;
      Resolved from;
      Issue found;
      if (!ResolveObjects(b, k, &from, &found, objects.ids)) {
        // "off the plate" with two plates: the one it stands on.
        if (found.kind == Issue::Kind::kQuestion && objects.ids.size() == 1) {
          const std::string support = SupportOf(objects.ids.front());
          const auto& c = found.question.candidates;
          if (!support.empty() && std::find(c.begin(), c.end(), support) != c.end())
            from.ids = {support};
        }
        if (from.ids.empty()) {
          if (k == e && found.kind == Issue::Kind::kRefusal) *issue = found;
          continue;
        }
      }
      if (from.ids.size() != 1) continue;
      const std::string& box = from.ids.front();
      for (const std::string& id : objects.ids) {
        const Object* o = scene_.Find(id);
        if (!o) continue;  // in the hand: taken already
        const scene::Resting r = scene_.RestingOn(*o);
        if (r.kind == scene::Resting::Kind::kTable || r.id != box) {
          issue->kind = Issue::Kind::kRefusal;
          issue->refusal = Refusal::kInfeasible;
          issue->reason = id + " is not " + (Find(scene_, box)->is_container() ? "in " : "on ") +
                          box + ": it stands " +
                          (r.kind == scene::Resting::Kind::kTable ? std::string("on the table")
                                                                  : "on " + r.id);
          return std::nullopt;
        }
      }
      std::size_t rest = k;
      while (rest < e && (Sep(rest) || Is(rest, {"and"}))) ++rest;
      return std::pair{box, rest};
    }
    return std::nullopt;
  }

  // What an object of the scene stands on or in; "" on the table (or not in the scene).
  std::string SupportOf(const std::string& id) const {
    const Object* o = scene_.Find(id);
    if (!o) return "";
    const scene::Resting r = scene_.RestingOn(*o);
    return r.kind == scene::Resting::Kind::kTable ? "" : r.id;
  }

  // Where the source's reference starts after "out of", "off (of)", "from (inside) (of)" at `p`;
  // nothing when no such words are there.
  std::optional<std::size_t> AfterSourceWords(std::size_t p) const {
    if (Is(p, {"out"}) && Is(p + 1, {"of", "from"})) return p + 2;
    if (Is(p, {"off"})) return p + (Is(p + 1, {"of", "from"}) ? 2 : 1);
    if (!Is(p, {"from"})) return std::nullopt;
    std::size_t b = p + (Is(p + 1, {"inside", "in", "on", "off", "out", "within"}) ? 2 : 1);
    if (Is(b, {"of"})) ++b;
    return b;
  }

  // Of `candidates`, the one standing on or in what the words at `p` take it from ("off the
  // plate", "out of the bowl", "from the tray"); nothing unless exactly one does.
  // With `all`: every one of them there ("everything off the tray"), when any is.
  std::optional<Resolved> OnTheSource(const std::vector<std::string>& candidates, std::size_t p,
                                      std::size_t e, bool all = false) {
    const std::optional<std::size_t> start = AfterSourceWords(p);
    if (!start) return std::nullopt;
    const std::size_t b = *start;
    for (std::size_t k = e; k > b; --k) {
      if (k < e && !(StartsLocation(k, e) || Is(k, {"and", "onto", "into"}) || Sep(k))) continue;
      Resolved from;
      Issue ignored;
      if (!ResolveObjects(b, k, &from, &ignored, all ? std::vector<std::string>{} : candidates) ||
          from.ids.size() != 1)
        continue;
      std::vector<std::string> on;
      for (const std::string& id : candidates) {
        const Object* o = scene_.Find(id);
        if (!o) continue;
        const scene::Resting r = scene_.RestingOn(*o);
        if (r.kind != scene::Resting::Kind::kTable && r.id == from.ids.front()) on.push_back(id);
      }
      if (on.empty() || (!all && on.size() != 1)) return std::nullopt;
      Resolved r;
      r.ids = on;
      r.group = on.size() > 1;
      return r;
    }
    return std::nullopt;
  }

  // "on each plate", "in every bowl", "next to each mug": as many objects of the kind named as
  // there are references, each with its own, the nearest pairs first.
  std::optional<bool> Distributive(const Resolved& objects, std::size_t p, std::size_t e,
                                   CFrame* f, Issue* issue) {
    std::size_t k = p;
    while (k < e && !(Is(k, {"each", "every"}) && !Is(k + 1, {"other"}))) ++k;
    if (k >= e || k == p || k + 1 >= e) return std::nullopt;
    Resolved references;
    Issue found;
    {
      Collectively all(&collective_);
      if (!ResolveObjects(k, e, &references, &found, objects.ids) || references.ids.size() < 2)
        return std::nullopt;
    }
    // Objects of the same kind as the one named ("a bowl": the bowls), not among the references.
    const Object* kind = Find(scene_, objects.ids.front());
    if (!kind) return std::nullopt;
    std::vector<std::string> pool = objects.ids;
    if (pool.size() < references.ids.size()) {
      pool.clear();
      for (const Object& o : scene_.objects) {
        if (o.class_id == kind->class_id &&
            std::find(references.ids.begin(), references.ids.end(), o.id) == references.ids.end())
          pool.push_back(o.id);
      }
    }
    if (pool.size() < references.ids.size()) {
      issue->kind = Issue::Kind::kRefusal;
      issue->refusal = Refusal::kMissingObject;
      issue->reason = "'" + Said(k, e) + "' is " + std::to_string(references.ids.size()) + " (" +
                      Names(references.ids) + "), but there " +
                      (pool.size() == 1 ? "is only one " + kind->name
                                        : "are only " + std::to_string(pool.size()) + " " +
                                              kind->name + "s") +
                      " to go with them";
      return false;
    }
    // The words before "each" with one reference: "on" + the reference, read by the grammar.
    const std::string prep = Said(p, k);
    std::vector<std::string> free = pool;
    f->goals.clear();
    f->objects.clear();
    for (const std::string& reference : references.ids) {
      const Eigen::Vector2d at = Find(scene_, reference)->FootprintCentroid();
      auto nearest = std::min_element(free.begin(), free.end(), [&](const auto& a, const auto& b) {
        return (StoodAt(a).value_or(at) - at).norm() < (StoodAt(b).value_or(at) - at).norm();
      });
      const std::string id = *nearest;
      free.erase(nearest);
      try {
        const ConstraintSet set =
            ParsePlacementPhrase(prep + " " + reference, scene_, id, PlaceOptions());
        f->goals.push_back({id, set.constraints, false, {}});
        f->objects.push_back(id);
      } catch (const scene::InputError& error) {
        issue->kind = Issue::Kind::kUnknown;
        issue->reason = error.message();
        return false;
      }
    }
    f->action = Action::kPlace;
    f->destination.clear();
    return true;
  }

  // "with the other fruit": in or on what most of them are in or on, or next to the nearest.
  std::optional<std::vector<Constraint>> WithOthers(const Resolved& objects, std::size_t b,
                                                    std::size_t e, Issue* issue,
                                                    std::vector<Constraint>* otherwise = nullptr) {
    Resolved others;
    Issue found;
    if (!ResolveObjects(b, e, &others, &found, objects.ids)) {
      if (found.kind == Issue::Kind::kRefusal) *issue = found;
      return std::nullopt;
    }
    std::map<std::string, int> supports;
    for (const std::string& id : others.ids) {
      const Object* o = scene_.Find(id);
      if (!o) continue;
      const scene::Resting r = scene_.RestingOn(*o);
      if (r.kind != scene::Resting::Kind::kTable) ++supports[r.id];
    }
    // The holders by how many of them they hold; a second one as the place to take when the
    // first is full ("with the other fruit": the bowl, or else the plate).
    std::vector<std::pair<int, std::string>> ranked;
    for (const auto& [id, count] : supports) ranked.emplace_back(-count, id);
    std::sort(ranked.begin(), ranked.end());
    auto in_or_on = [&](const std::string& id) {
      return std::vector<Constraint>{Constraint::Relative(
          scene_.Find(id)->is_container() ? Relation::kInside : Relation::kOnTopOf, {id})};
    };
    if (!ranked.empty() && -2 * ranked[0].first >= static_cast<int>(others.ids.size())) {
      if (otherwise && ranked.size() > 1) *otherwise = in_or_on(ranked[1].second);
      return in_or_on(ranked[0].second);
    }
    // Next to the nearest of them.
    const std::optional<Eigen::Vector2d> from = StoodAt(objects.ids.front());
    std::string nearest;
    double d = std::numeric_limits<double>::infinity();
    for (const std::string& id : others.ids) {
      const Object* o = scene_.Find(id);
      if (!o) continue;
      const double here = from ? (o->FootprintCentroid() - *from).norm() : 0.0;
      if (here < d) {
        d = here;
        nearest = id;
      }
    }
    if (nearest.empty()) return std::nullopt;
    return std::vector<Constraint>{Constraint::Relative(Relation::kNextTo, {nearest})};
  }

  // "put the mug right of the plate, then put the apple on it": "it" on or in something that
  // holds nothing (the mug) is the last object mentioned that can (the plate), with a note.
  void PronounOfAHolder(const std::string& object, std::size_t p, std::size_t e,
                        std::vector<Constraint>& destination) {
    bool pronoun = false;
    bool said_on = false;  // "on it" of a mug reads as inside it; a person means on something
    for (std::size_t i = p; i < e; ++i) {
      pronoun = pronoun || Is(i, {"it", "that", "this"});
      said_on = said_on || Is(i, {"on", "onto", "upon"});
    }
    if (!pronoun) return;
    for (Constraint& c : destination) {
      if (c.negated || c.reference.size() != 1) continue;
      const bool on = c.relation == Relation::kOnTopOf || said_on;
      if (c.relation != Relation::kOnTopOf && c.relation != Relation::kInside) continue;
      const Object* r = scene_.Find(c.reference.front());
      if (!r || (on ? r->is_support() : r->is_container())) continue;
      for (auto it = local_.mentioned.rbegin(); it != local_.mentioned.rend(); ++it) {
        const Object* o = scene_.Find(*it);
        if (!o || o->id == object || o->id == r->id) continue;
        if (!(on ? o->is_support() : o->is_container())) continue;
        Note({"taking '" + Said(p, e) + "' as " + (on ? "on top of " : "inside ") + o->id + " (" +
              r->id + " holds nothing " + (on ? "on top" : "inside") + ")"});
        c.reference = {o->id};
        c.relation = on ? Relation::kOnTopOf : Relation::kInside;
        break;
      }
    }
  }

  // "next to the peach" when the peach lies on the plate: on the plate too, beside it (the
  // table around a plate is rarely next to what is on it). Only for next to and near, when every
  // reference rests on the same support or in the same container and nothing else says where.
  // True when it added the support (the place said is then the fallback: Frame::otherwise).
  bool OnTheSameSupport(const std::string& object, std::vector<Constraint>& destination) const {
    std::string support;
    bool inside = false;
    for (const Constraint& c : destination) {
      if (constraints::SetsHeight(c.relation) && !c.negated) return false;
      if (c.negated || c.reference.empty()) continue;
      if (c.relation != Relation::kNextTo && c.relation != Relation::kNear) return false;
      for (const std::string& id : c.reference) {
        const Object* o = scene_.Find(id);
        if (!o) return false;
        const scene::Resting r = scene_.RestingOn(*o);
        if (r.kind == scene::Resting::Kind::kTable || (!support.empty() && r.id != support))
          return false;
        support = r.id;
        inside = r.kind == scene::Resting::Kind::kInside;
      }
    }
    if (support.empty() || support == object) return false;
    destination.insert(destination.begin(),
                       Constraint::Relative(inside ? Relation::kInside : Relation::kOnTopOf, {support}));
    return true;
  }

  // "a little to the left", "10 cm to the right", "a bit closer to me", "further back", "closer
  // to the plate": where the object is, shifted. Nothing when the words are no relative motion.
  std::optional<std::vector<Constraint>> RelativeMotion(const std::string& id, std::size_t p,
                                                        std::size_t e, Issue* issue) {
    std::optional<double> amount;
    bool explicit_amount = false;
    std::string direction;
    std::size_t i = p;
    std::optional<std::string> toward;  // "closer to the plate": an object
    bool closer = true;
    auto read_amount = [&]() {
      if (i >= e) return;
      if (const auto end = lex_.QuantityPhrases().LongestAt(t_, i); end && *end <= e) {
        // "further"/"more" are also words of directions ("further back"): only as amounts
        // when a direction follows.
        if (Is(i, {"further", "farther"}) && *end < e && Is(*end, {"from", "away"})) return;
        amount = lex_.QuantityOf(Words(i, *end));
        i = *end;
        return;
      }
      std::size_t k = i;
      if (Is(k, {"about", "around", "roughly", "approximately", "by", "some", "exactly", "just"})) ++k;
      double value = 0.0;
      std::size_t after = k;
      if (Is(k, {"half"})) {
        // "half a metre"
        value = 0.5;
        after = Is(k + 1, {"a", "an"}) ? k + 2 : k + 1;
      } else if (Is(k, {"a", "an", "one"}) && k + 1 < e && UnitMetres(t_[k + 1].text, 1.0)) {
        // "a metre", "an inch"
        value = 1.0;
        after = k + 1;
      } else if (k < e && IsNumber(t_[k].text)) {
        value = std::strtod(t_[k].text.c_str(), nullptr);
        after = k + 1;
      } else if (k < e) {
        if (const auto n = NumberWord(t_[k].text)) {
          value = *n;
          after = k + 1;
        }
      }
      if (after > k && after < e) {
        if (const auto metres = UnitMetres(t_[after].text, value)) {
          amount = *metres;
          explicit_amount = true;
          i = after + 1;
        }
      }
    };
    read_amount();
    if (Is(i, {"more"})) ++i;
    if (Is(i, {"to", "towards", "toward"}) && Is(i + 1, {"the"}) &&
        Is(i + 2, {"left", "right", "front", "back"})) {
      // "to the left" as a motion needs an amount ("a bit to the left", "to the left a little");
      // alone it is a side.
      direction = t_[i + 2].text;
      i += Is(i + 3, {"side"}) ? 4 : 3;
      if (!amount && !Is(p, {"further", "farther", "more"})) {
        read_amount();
        if (!amount || i < e) return std::nullopt;
      }
    } else if (const auto end = lex_.RelativeDirections().LongestAt(t_, i); end && *end <= e) {
      direction = *lex_.RelativeDirectionOf(Words(i, *end));
      i = *end;
    } else if (Is(i, {"closer", "nearer"}) && Is(i + 1, {"to"})) {
      toward = Said(i + 2, e);
      i = e;
    } else if (Is(i, {"further", "farther"}) && Is(i + 1, {"away", "from"})) {
      closer = false;
      std::size_t k = i + 1;
      if (Is(k, {"away"})) ++k;
      if (Is(k, {"from"})) ++k;
      toward = Said(k, e);
      i = e;
    }
    if (direction.empty() && !toward) return std::nullopt;
    if (i < e) read_amount();
    if (i < e) return std::nullopt;  // more words: a location of its own
    const Object* object = Find(scene_, id);
    if (!object) return std::nullopt;
    // Where it is: on the table, or where it was taken from when held.
    Eigen::Vector2d from = object->FootprintCentroid();
    if (scene_.held && scene_.held->id == id) {
      const auto it = local_.previous.find(id);
      if (it == local_.previous.end()) return std::nullopt;
      from = it->second.centroid;
    }
    if (toward) {
      Referents referents(scene_, &local_, lex_);
      referents.set_exclude({id});
      Resolved target;
      try {
        target = referents.Resolve(*toward);
      } catch (const ReferenceError& error) {
        if (error.kind() == ReferenceError::Kind::kMissing) {
          issue->kind = Issue::Kind::kRefusal;
          issue->refusal = Refusal::kMissingObject;
          issue->reason = error.message();
        }
        return std::nullopt;
      }
      if (target.ids.size() != 1 || !scene_.Find(target.ids.front())) return std::nullopt;
      const Object& reference = *scene_.Find(target.ids.front());
      // "5 cm closer to the mug", "10 cm further from the plate": that far along the line
      // between them.
      if (explicit_amount && amount) {
        Eigen::Vector2d along = reference.FootprintCentroid() - from;
        if (along.norm() > 1e-6) {
          along.normalize();
          const Eigen::Vector2d to = from + (closer ? 1.0 : -1.0) * *amount * along;
          return std::vector<Constraint>{
              Constraint::At(to, std::max(kLeastTolerance, 0.1 * *amount))};
        }
      }
      const double gap = scene::SignedDistance(object->Footprint(), reference.Footprint());
      Constraint c = Constraint::Relative(closer ? Relation::kNear : Relation::kFarFrom,
                                          {reference.id});
      if (closer) {
        c.thresholds.max_gap = std::max(kLeastTolerance, gap - amount.value_or(0.5 * gap));
        c.thresholds.gap = std::max(0.01, 0.5 * *c.thresholds.max_gap);
      } else {
        c.thresholds.min_gap = gap + amount.value_or(kDefaultShift);
      }
      return std::vector<Constraint>{c};
    }
    const double d = amount.value_or(kDefaultShift);
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    if (direction == "left") offset = {0.0, d};
    if (direction == "right") offset = {0.0, -d};
    if (direction == "user_left") offset = {0.0, -d};
    if (direction == "user_right") offset = {0.0, d};
    if (direction == "back" || direction == "user") offset = {d, 0.0};
    if (direction == "front" || direction == "robot") offset = {-d, 0.0};
    const double tolerance =
        explicit_amount ? std::max(kLeastTolerance, 0.1 * d) : std::max(kLeastTolerance, 0.4 * d);
    // Past the edge: no pose there, and the user should hear why.
    const Eigen::Vector2d to = from + offset;
    const Eigen::Vector2d half = 0.5 * scene_.table.size;
    if (std::abs(to.x()) > half.x() + tolerance || std::abs(to.y()) > half.y() + tolerance) {
      issue->kind = Issue::Kind::kRefusal;
      issue->refusal = Refusal::kOffTable;
      issue->reason = "'" + Said(p, e) + "' takes " + id + " past the table's edge (the table is " +
                      scene::FormatMetres(scene_.table.size.y()) + " wide and " +
                      scene::FormatMetres(scene_.table.size.x()) + " deep)";
      return std::nullopt;
    }
    return std::vector<Constraint>{Constraint::At(to, tolerance)};
  }

  // Goals of a frame that the planner does not compute from the task library.
  void FinishFrame(CFrame& f) {
    if (f.action == Action::kReturn) {
      f.goals.clear();
      for (const std::string& id : f.objects) {
        const auto it = local_.previous.find(id);
        if (it == local_.previous.end()) continue;
        const Discourse::Place& was = it->second;
        // Back on or in what it stood on, where it stood.
        std::vector<Constraint> back = {Constraint::At(was.centroid, kReturnTolerance)};
        if (!was.on.empty() && scene_.Find(was.on)) {
          back.insert(back.begin(), Constraint::Relative(was.inside ? Relation::kInside
                                                                    : Relation::kOnTopOf,
                                                         {was.on}));
          back.back() = Constraint::At(was.centroid, 2.0 * kReturnTolerance);
        }
        f.goals.push_back({id, back, false, {}});
      }
      return;
    }
    if (f.goals.empty()) RebuildGoals(f);
  }

  void RebuildGoals(CFrame& f) {
    f.goals.clear();
    if (f.action == Action::kPick || f.action == Action::kRelease || f.action == Action::kShow)
      return;
    std::vector<Constraint> where = f.destination;
    if (f.to_user) where = {Constraint::InRegion(Region::kFrontSide, constraints::Frame::kUser)};
    if (where.empty()) return;
    for (const std::string& id : f.objects) {
      f.goals.push_back({id, where, false, f.to_user ? std::vector<Constraint>{} : f.otherwise});
    }
  }

  // ---- Tasks and the actions over several objects -----------------------------------------------

  ClauseResult Task(const std::string& task, std::size_t p, std::size_t e) {
    ClauseResult out;
    Collectively collectively(&collective_);
    CFrame f;
    f.action = Action::kMake;
    f.task = task;
    f.said = Said(p, e);
    // The side: "to the right", "on my left".
    for (std::size_t i = p; i < e; ++i) {
      if (Is(i, {"right"})) f.side = Is(i - 1, {"my"}) ? "left_side" : "right_side";
      if (Is(i, {"left"})) f.side = Is(i - 1, {"my"}) ? "right_side" : "left_side";
    }
    // The objects the user names: "clear the table of fruits", "clear the cans off the table",
    // "make a bowl of fruits with the apple and the pear".
    for (std::size_t i = p; i < e; ++i) {
      std::size_t from = e;
      std::size_t to = e;
      if (Is(i, {"of", "with", "using"}) && i + 1 < e && !tasks_.TaskIn(t_, i, std::min(i + 3, e))) {
        from = i + 1;
      } else if (Is(i, {"from", "off"}) && Is(i + 1, {"the"}) && Is(i + 2, {"table"})) {
        from = p;
        while (from < i && lex_.VerbAt(t_, from)) ++from;
        if (Is(from, {"away", "up", "off"})) ++from;
        to = i;
      }
      if (from >= to) continue;
      while (to > from && (Is(to - 1, {"to", "the", "left", "right", "side", "my", "on"}) ||
                           Sep(to - 1))) {
        if (Is(to - 1, {"left", "right", "side"})) {
          std::size_t k = to - 1;
          while (k > from && !Is(k, {"to", "on"})) --k;
          to = k;
          continue;
        }
        --to;
      }
      Resolved named;
      Issue issue;
      if (from < to && ResolveObjects(from, to, &named, &issue)) {
        f.objects = named.ids;
        Note(named.notes);
        break;
      }
      if (issue.kind == Issue::Kind::kRefusal || issue.kind == Issue::Kind::kQuestion) {
        out.issue = issue;
        return out;
      }
    }
    // "tidy up the tools", "clear away the cans": the verb's object.
    if (f.objects.empty()) {
      std::size_t from = p;
      while (from < e && lex_.VerbAt(t_, from)) from = lex_.VerbAt(t_, from)->end;
      while (from < e && Is(from, {"up", "away", "off", "out"})) ++from;
      std::size_t to = e;
      while (to > from && Sep(to - 1)) --to;
      Resolved named;
      Issue issue;
      // (Not the task's own words: "make me a fruit bowl" names no fruit bowl to move.)
      if (from > p && from < to && !tasks_.TaskIn(t_, from, to) &&
          ResolveObjects(from, to, &named, &issue)) {
        f.objects = named.ids;
        Note(named.notes);
      }
    }
    const TaskGoals goals = tasks_.Goals(task, f.objects, f.side, scene_);
    if (!goals.refusal.empty()) return Refuse(Refusal::kInfeasible, goals.refusal);
    out.frames.push_back(f);
    return out;
  }

  // gather, fill, empty, stack, clear, arrange over named objects.
  ClauseResult Collective(const VerbMatch& verb, std::size_t at, std::size_t e) {
    ClauseResult out;
    Collectively collectively(&collective_);
    CFrame f;
    f.action = verb.action;
    f.said = Said(at, e);
    Action act = verb.action;
    // "stack the cans into a tower", "pile them up in a stack": the shape is the verb's.
    if (act == Action::kStack || act == Action::kArrange) {
      for (std::size_t i = at + 1; i + 1 < e; ++i) {
        if (!Is(i, {"into", "in", "as", "to", "like"})) continue;
        std::size_t k = i + 1;
        if (Is(k, {"a", "an", "one", "the"})) ++k;
        if (Is(k, {"single", "neat", "nice", "tidy", "tall", "straight", "little"})) ++k;
        if (k + 1 == e && Is(k, {"tower", "pile", "stack", "column", "heap", "row", "line"})) {
          e = i;
          break;
        }
      }
    }
    // "clear (off) the plate", "clear the bowl": what is on or in it comes off, as emptying.
    if (act == Action::kClear) {
      std::size_t b = at;
      while (b < e && Is(b, {"off", "up", "away", "out"})) ++b;
      Resolved one;
      Issue ignored;
      if (ResolveObjects(b, e, &one, &ignored) && one.ids.size() == 1) {
        const Object* o = Find(scene_, one.ids.front());
        if (o && (o->is_container() || o->is_support())) {
          act = Action::kEmpty;
          f.action = Action::kEmpty;
          at = b;
        }
      } else if (!one.ids.empty() &&
                 std::all_of(one.ids.begin(), one.ids.end(), [&](const std::string& id) {
                   const Object* o = Find(scene_, id);
                   return o && (o->is_container() || o->is_support());
                 })) {
        // "clear both plates": each of them, and nothing goes from one onto another.
        for (const std::string& id : one.ids) {
          const Object& box = *Find(scene_, id);
          CFrame each = f;
          each.action = Action::kEmpty;
          each.container = id;
          for (const Object& o : scene_.objects) {
            const scene::Resting r = scene_.RestingOn(o);
            if (r.kind == scene::Resting::Kind::kTable || r.id != id) continue;
            each.objects.push_back(o.id);
            std::vector<Constraint> goal;
            for (const std::string& other : one.ids) {
              const Object& cleared = *Find(scene_, other);
              goal.push_back(Constraint::Relative(
                  cleared.is_container() ? Relation::kInside : Relation::kOnTopOf, {other}).Not());
            }
            goal.push_back(Constraint::Relative(Relation::kNear, {box.id}));
            each.goals.push_back({o.id, goal, false, {}});
          }
          out.frames.push_back(each);
        }
        return out;
      }
    }
    if (act == Action::kEmpty || act == Action::kFill) {
      // "fill the bowl with the fruit", "empty the bowl (onto the table)".
      std::size_t with = e;
      for (std::size_t i = at; i < e; ++i) {
        if (Is(i, {"with", "of", "using"})) {
          with = i;
          break;
        }
      }
      std::size_t container_end = with;
      for (std::size_t i = at; i < with; ++i) {
        if (Is(i, {"onto", "on", "into"}) && i > at) {
          container_end = i;
          break;
        }
      }
      Resolved container;
      if (!ResolveObjects(at, container_end, &container, &out.issue)) return out;
      if (container.ids.size() != 1) {
        return Refuse(Refusal::kNotUnderstood, "which container do you mean?");
      }
      const Object& box = *Find(scene_, container.ids.front());
      f.container = box.id;
      if (act == Action::kEmpty) {
        for (const Object& o : scene_.objects) {
          const scene::Resting r = scene_.RestingOn(o);
          if (r.kind != scene::Resting::Kind::kTable && r.id == box.id) f.objects.push_back(o.id);
        }
        if (f.objects.empty()) {
          // Nothing to do is no failure: the container is empty already.
          out.frames.push_back(f);
          return out;
        }
        for (const std::string& id : f.objects) {
          f.goals.push_back({id,
                             {Constraint::Relative(box.is_container() ? Relation::kInside
                                                                      : Relation::kOnTopOf,
                                                   {box.id})
                                  .Not(),
                              Constraint::Relative(Relation::kNear, {box.id})},
                             false, {}});
        }
        out.frames.push_back(f);
        return out;
      }
      Resolved items;
      if (with < e) {
        if (!ResolveObjects(with + 1, e, &items, &out.issue, {box.id})) return out;
      } else {
        for (const Object& o : scene_.objects) {
          if (o.HasCategory("fruit")) items.ids.push_back(o.id);
        }
      }
      if (items.ids.empty()) return Refuse(Refusal::kMissingObject, "there is nothing to fill " + box.id + " with");
      f.objects = items.ids;
      f.destination = {Constraint::Relative(
          box.is_container() || !box.is_support() ? Relation::kInside : Relation::kOnTopOf,
          {box.id})};
      RebuildGoals(f);
      out.frames.push_back(f);
      return out;
    }
    // gather, stack, clear, arrange: the objects, then maybe where ("together in the middle").
    ClauseResult placed = ObjectAndPlace(Action::kPlace, at, e, true);
    if (!placed.ok()) return placed;
    CFrame p = placed.frames.front();
    f.objects = p.objects;
    if (verb.action == Action::kStack) {
      // "stack the tuna can on the pudding box": a place said is the place.
      if (!p.destination.empty()) {
        p.action = Action::kPlace;
        out.frames.push_back(p);
        return out;
      }
      std::vector<const Object*> pile;
      for (const std::string& id : f.objects) pile.push_back(Find(scene_, id));
      const TaskGoals stack = StackGoals(pile);
      if (stack.items.empty()) return Refuse(Refusal::kInfeasible, stack.refusal);
      if (!stack.refusal.empty()) Note({"leaving out of the stack: " + stack.refusal});
      f.goals = stack.items;
      f.objects.clear();
      if (const Object* bottom = Find(scene_, stack.items.front().constraints.front().reference.front()))
        f.objects.push_back(bottom->id);
      for (const GoalItem& g : stack.items) f.objects.push_back(g.object);
      out.frames.push_back(f);
      return out;
    }
    if (!p.destination.empty() && verb.action != Action::kGather) {
      p.action = Action::kPlace;
      out.frames.push_back(p);
      return out;
    }
    // Gather (and clear or arrange with no place): next to each other, around the one nearest
    // the middle of the table, or the place said.
    if (f.objects.size() < 2 && p.destination.empty()) {
      return Refuse(Refusal::kNotUnderstood, "gathering needs several objects");
    }
    f.goals = SaysWhere(p) && p.destination.empty() ? p.goals : Together(f.objects, p.destination);
    if (f.objects.size() < 2) f.goals = p.goals;
    out.frames.push_back(f);
    return out;
  }

  // Objects next to one another, around the one nearest the middle of the table (it goes first),
  // all of them `where` when a place is said.
  std::vector<GoalItem> Together(const std::vector<std::string>& ids,
                                 const std::vector<Constraint>& where) const {
    std::vector<std::string> order = ids;
    auto centre = [&](const std::string& id) {
      const std::optional<Eigen::Vector2d> at = StoodAt(id);
      return at ? at->norm() : 0.0;
    };
    std::stable_sort(order.begin(), order.end(), [&](const std::string& a, const std::string& b) {
      return centre(a) < centre(b);
    });
    std::vector<Constraint> in = where;
    if (in.empty() && order.size() > 2) {
      // No place said: one part of the table, the one most of them are in already; the first
      // of them there is the one the others gather around.
      int best = 0;
      for (const Region region : {Region::kCenter, Region::kLeftSide, Region::kRightSide,
                                  Region::kFrontSide, Region::kBackSide}) {
        const Constraint c = Constraint::InRegion(region);
        std::vector<std::string> inside;
        for (const std::string& id : order) {
          if (!scene_.Find(id)) continue;
          try {
            if (constraints::HoldsInScene(scene_, constraints::ConstraintSet::For(id, {c})))
              inside.push_back(id);
          } catch (const scene::InputError&) {
          }
        }
        if (static_cast<int>(inside.size()) > best) {
          best = static_cast<int>(inside.size());
          in = {c};
          std::stable_partition(order.begin(), order.end(), [&](const std::string& id) {
            return id == inside.front();
          });
        }
      }
    }
    std::vector<GoalItem> goals;
    for (const std::string& id : order) {
      std::vector<Constraint> c = in;
      if (id != order.front()) c.push_back(Constraint::Relative(Relation::kNextTo, {order.front()}));
      if (!c.empty()) goals.push_back({id, c, false, {}});
    }
    return goals;
  }

  // "swap the apple and the orange", "switch the apple with the pear", "swap the places of A and
  // B", "exchange A for B": one is parked, the other takes its place, the first takes the other's.
  ClauseResult Swap(std::size_t at, std::size_t e) {
    ClauseResult out;
    while (at < e && Is(at, {"the", "places", "place", "positions", "position", "of", "around",
                              "over", "spots", "round"})) {
      ++at;
    }
    while (e > at && Is(e - 1, {"around", "over", "round", "places", "positions", "spots",
                                "places", "back"})) {
      --e;
    }
    Resolved pair;
    for (std::size_t k = at + 1; k + 1 < e && pair.ids.size() != 2; ++k) {
      if (!Is(k, {"with", "for", "and"})) continue;
      Resolved a, b;
      Issue first, second;
      if (!ResolveObjects(at, k, &a, &first)) {
        if (first.kind != Issue::Kind::kUnknown) {
          out.issue = first;
          return out;
        }
        continue;
      }
      if (!ResolveObjects(k + 1, e, &b, &second)) {
        if (second.kind != Issue::Kind::kUnknown) {
          out.issue = second;
          return out;
        }
        continue;
      }
      if (a.ids.size() == 1 && b.ids.size() == 1 && a.ids != b.ids) {
        pair.ids = {a.ids.front(), b.ids.front()};
        Note(a.notes);
        Note(b.notes);
      }
    }
    if (pair.ids.size() != 2) {
      Resolved both;
      if (!ResolveObjects(at, e, &both, &out.issue)) return out;
      if (both.ids.size() != 2) {
        return Refuse(Refusal::kNotUnderstood, "a swap needs two objects, but '" + Said(at, e) +
                                                   "' names " + Names(both.ids));
      }
      pair = both;
    }
    const Object* a = scene_.Find(pair.ids[0]);
    const Object* b = scene_.Find(pair.ids[1]);
    if (!a || !b) return Refuse(Refusal::kInfeasible, "both objects must be on the table to swap");
    CFrame f;
    f.action = Action::kSwap;
    f.objects = pair.ids;
    f.said = Said(at, e);
    const Eigen::Vector2d pa = a->FootprintCentroid();
    const Eigen::Vector2d pb = b->FootprintCentroid();
    // Parked clear of both places, then each where the other was.
    f.goals.push_back({a->id,
                       {Constraint::At(pa, 0.08).Not(), Constraint::At(pb, 0.12).Not()},
                       true, {}});
    // Where one stood on or in something (the plum on the plate), the other goes on or in it
    // there: the support stays where it is.
    auto where_it_stood = [&](const Object& o, const Eigen::Vector2d& p) {
      const scene::Resting r = scene_.RestingOn(o);
      const Object* holder = r.kind == scene::Resting::Kind::kTable ? nullptr : scene_.Find(r.id);
      if (!holder) return std::vector<Constraint>{Constraint::At(p, kReturnTolerance)};
      return std::vector<Constraint>{
          Constraint::Relative(holder->is_container() ? Relation::kInside : Relation::kOnTopOf,
                               {holder->id}),
          Constraint::At(p, 0.08)};
    };
    f.goals.push_back({b->id, where_it_stood(*a, pa), false, {}});
    f.goals.push_back({a->id, where_it_stood(*b, pb), false, {}});
    out.frames.push_back(f);
    return out;
  }

  // ---- Results --------------------------------------------------------------------------------

  ClauseResult Refuse(Refusal refusal, std::string reason) {
    ClauseResult out;
    out.issue.kind = Issue::Kind::kRefusal;
    out.issue.refusal = refusal;
    out.issue.reason = std::move(reason);
    return out;
  }

  void Note(const std::vector<std::string>& notes) {
    for (const std::string& n : notes) {
      if (std::find(out_.notes.begin(), out_.notes.end(), n) == out_.notes.end())
        out_.notes.push_back(n);
    }
  }

  void Report(const Issue& issue) {
    switch (issue.kind) {
      case Issue::Kind::kQuestion:
        out_.question = issue.question;
        break;
      case Issue::Kind::kRefusal:
        out_.refusal = issue.refusal;
        out_.reason = issue.reason;
        break;
      case Issue::Kind::kUnknown:
      case Issue::Kind::kNone:
        out_.refusal = Refusal::kNotUnderstood;
        out_.reason = "I do not understand \"" + text_ + "\"" +
                      (issue.reason.empty() ? "" : " (" + issue.reason + ")");
        break;
    }
  }

  // What this frame leaves for the next clause: "it", "them", "the same place".
  void Remember(const CFrame& f) {
    saved_.push_back({local_, it_, previous_, generation_});
    Changed();
    for (const Constraint& c : f.destination) {
      for (const std::string& id : c.reference) local_.Mention(id);
    }
    for (const std::string& id : f.objects) local_.Mention(id);
    if (!f.objects.empty()) it_ = f.objects.back();
    // "the apple and the orange on the plate, and the mug next to it": "it" is one thing, the
    // plate, not one of the several just moved.
    if (f.objects.size() > 1) {
      for (const Constraint& c : f.destination) {
        if (!c.negated && c.reference.size() == 1) {
          it_ = c.reference.front();
          local_.Mention(it_);
          break;
        }
      }
    }
    if (f.objects.size() > 1) local_.last_group = f.objects;
    if (!f.destination.empty()) local_.last_destination = f.destination;
    frames_.push_back(f);
    previous_ = &frames_.back();
  }

  // Undoes the last Remember (a reading tried and dropped).
  void Forget() {
    local_ = saved_.back().discourse;
    it_ = saved_.back().it;
    previous_ = saved_.back().previous;
    generation_ = saved_.back().generation;
    saved_.pop_back();
    frames_.pop_back();
  }

  struct Saved {
    Discourse discourse;
    std::string it;
    const CFrame* previous;
    std::uint64_t generation;
  };
  std::vector<Saved> saved_;

  // The discourse changed (a clause remembered, a binding made): what noun phrases resolve to
  // may change with it. Each state has its own number; Forget returns to the one before.
  void Changed() { generation_ = ++last_generation_; }
  std::uint64_t generation_ = 0;
  std::uint64_t last_generation_ = 0;
  int clause_splits_ = 0;  // Coordinated's, for the whole command (kMaxClauseSplits)
  // ResolveObjects' answers in this parse: the grammar tries the same spans under many readings.
  struct Memo {
    bool ok;
    Resolved resolved;
    Issue issue;
  };
  std::map<std::string, Memo> resolved_;
  ReferentCache referent_cache_;

  std::string text_;
  const scene::Scene& scene_;
  Discourse local_;
  const Lexicon& lex_;
  const TaskLibrary& tasks_;
  Tokens t_;
  bool keep_others_ = false;
  CommandParse out_;
  std::map<std::string, std::vector<std::string>> bindings_;
  std::string it_;
  // Inside a task or a collective verb: "the fruit" is all of it.
  bool collective_ = false;
  // The clause at hand said "please".
  bool polite_ = false;
  // ObjectAndPlace's second pass, where "the one" may stand alone.
  bool bare_one_ = false;
  // The viewpoint its sentence began with ("from where I'm standing, …"), "" for none.
  std::string viewpoint_;
  std::deque<CFrame> frames_;  // stable addresses for previous_
  std::string place_seed_;     // what the object's description named, while its place is read
  struct PlaceMemo {
    std::optional<constraints::ConstraintSet> set;
    std::exception_ptr error;
    std::optional<std::string> plain_error;  // Place()
  };
  std::map<std::string, PlaceMemo> places_;  // ParsePlace's answers
  const CFrame* previous_ = nullptr;
};

}  // namespace

const char* RefusalCode(Refusal refusal) {
  switch (refusal) {
    case Refusal::kNone:
      return "";
    case Refusal::kMissingObject:
      return "missing_object";
    case Refusal::kOffTable:
      return "off_table";
    case Refusal::kNotMovable:
      return "not_movable";
    case Refusal::kUnsupportedAction:
      return "unsupported_action";
    case Refusal::kUnsafe:
      return "unsafe";
    case Refusal::kInfeasible:
      return "infeasible";
    case Refusal::kNotUnderstood:
      return "not_understood";
  }
  return "";
}

std::optional<Refusal> RefusalNamed(std::string_view code) {
  for (Refusal r : {Refusal::kMissingObject, Refusal::kOffTable, Refusal::kNotMovable,
                    Refusal::kUnsupportedAction, Refusal::kUnsafe, Refusal::kInfeasible,
                    Refusal::kNotUnderstood}) {
    if (code == RefusalCode(r)) return r;
  }
  return std::nullopt;
}

std::vector<std::string> CommandParse::Mentioned() const {
  std::vector<std::string> out;
  auto add = [&](const std::string& id) {
    if (!id.empty() && std::find(out.begin(), out.end(), id) == out.end()) out.push_back(id);
  };
  for (const Frame& f : frames) {
    for (const std::string& id : f.objects) add(id);
    for (const Constraint& c : f.destination) {
      for (const std::string& id : c.reference) add(id);
    }
  }
  return out;
}

namespace {

// The command with its misspelt words corrected ("mvoe the plum nxet to the pear"), and a note
// for each; nothing when no word needs it. Words of the scene's names are never corrected.
// The most distinct unknown words a command may hold for its typos to be corrected.
constexpr std::size_t kMaxTypos = 8;

std::optional<std::pair<std::string, std::vector<std::string>>> Corrected(
    std::string_view command, const scene::Scene& scene, const Lexicon& lexicon) {
  std::set<std::string, std::less<>> names;
  for (const Object& o : scene.objects) {
    for (const std::string& w : language::Words(scene::Lowercase(o.name))) names.insert(w);
    names.insert(scene::Lowercase(o.id));
  }
  // A command with many words the lexicon does not know is not one with typos; looking each up
  // (against every known word) would cost more than the command is worth.
  const std::vector<Token> tokens = Tokenize(command);
  std::set<std::string, std::less<>> unknown;
  for (const Token& t : tokens) {
    if (!t.separator && !names.count(t.text) && !lexicon.Knows(t.text)) unknown.insert(t.text);
  }
  if (unknown.size() > kMaxTypos) return std::nullopt;
  std::string out;
  std::vector<std::string> notes;
  std::size_t copied = 0;
  for (const Token& t : tokens) {
    if (t.separator || names.count(t.text)) continue;
    const std::string written = scene::Lowercase(command.substr(t.begin, t.end - t.begin));
    if (written != t.text) continue;  // a contraction spelt out, a unit split: not a typo
    const auto fix = lexicon.Correction(t.text);
    if (!fix) continue;
    out += std::string(command.substr(copied, t.begin - copied)) + *fix;
    copied = t.end;
    notes.push_back("taking '" + std::string(command.substr(t.begin, t.end - t.begin)) +
                    "' as '" + *fix + "'");
  }
  if (notes.empty()) return std::nullopt;
  out += std::string(command.substr(copied));
  return std::pair{out, notes};
}

}  // namespace

CommandParse ParseCommand(std::string_view command, const scene::Scene& scene,
                          const Discourse& discourse, const CommandOptions& options) {
  const internal::ReadingScope scope;  // what the readings of this command share
  // Text no person says: not UTF-8, or past the limit. Refused before any work grows with it.
  if (std::string problem = CommandTextProblem(command); !problem.empty()) {
    CommandParse refused;
    refused.refusal = Refusal::kNotUnderstood;
    refused.reason = std::move(problem);
    return refused;
  }
  CommandParse first = Parser(command, scene, discourse, options).Run();
  if (first.refusal != Refusal::kNotUnderstood) return first;
  // Read again with the words it does not know taken as the known words they misspell.
  const auto corrected = Corrected(command, scene, *options.lexicon);
  if (!corrected) return first;
  CommandParse second = Parser(corrected->first, scene, discourse, options).Run();
  if (second.refusal == Refusal::kNotUnderstood) return first;
  second.notes.insert(second.notes.begin(), corrected->second.begin(), corrected->second.end());
  return second;
}

std::optional<std::vector<std::string>> ResolveAnswer(std::string_view answer,
                                                      const scene::Scene& scene,
                                                      const Question& question,
                                                      const CommandOptions& options) {
  // The answer is read in the whole scene ("the one closer to the pear", "the one on your
  // right"), and only the candidates may be it: "the banana", "the left one", "both".
  Tokens tokens = Tokenize(answer);
  std::size_t b = 0;
  std::size_t e = tokens.size();
  const Lexicon& lexicon = *options.lexicon;
  while (b < e && (tokens[b].separator || lexicon.Politeness().LongestAt(tokens, b) ||
                   tokens[b].text == "i" || tokens[b].text == "mean" || tokens[b].text == "meant" ||
                   tokens[b].text == "meaning")) {
    if (const auto end = lexicon.Politeness().LongestAt(tokens, b)) {
      b = *end;
    } else {
      ++b;
    }
  }
  // "the lemon, not the banana": the part that says which is not meant goes.
  for (std::size_t k = b + 1; k < e; ++k) {
    if (tokens[k].text == "not" && !tokens[k].separator) {
      e = k;
      break;
    }
  }
  while (e > b && (tokens[e - 1].separator || tokens[e - 1].text == "please" ||
                   tokens[e - 1].text == "one" || tokens[e - 1].text == "but")) {
    if (tokens[e - 1].text == "one" && e - 1 > b && lexicon.Ordinal(tokens[e - 2].text)) break;
    --e;
  }
  if (b >= e) return std::nullopt;
  const std::string words = Join(tokens, b, e);
  if (words == "both" || words == "all" || words == "both of them" || words == "all of them" ||
      words == "either" || words == "any" || words == "either one" || words == "any of them" ||
      words == "whichever" || words == "doesn't matter" || words == "does not matter" ||
      words == "any one" || words == "you choose" || words == "you pick") {
    if (words.rfind("both", 0) == 0 || words.rfind("all", 0) == 0) return question.candidates;
    return std::vector<std::string>{question.candidates.front()};
  }
  // A question with no candidates ("which object do you mean by 'it'?"): any object named.
  if (question.candidates.empty()) {
    Referents referents(scene, nullptr, lexicon);
    const OrError<Resolved> r = referents.TryResolve(answer, tokens, b, e);
    if (const auto* found = std::get_if<Resolved>(&r); found && !found->ids.empty())
      return found->ids;
    return std::nullopt;
  }
  // Among the candidates alone first (the left one of them), then in the whole scene.
  scene::Scene among = scene;
  among.objects.clear();
  for (const std::string& id : question.candidates) {
    if (const Object* o = scene.Find(id)) among.objects.push_back(*o);
  }
  const std::string said(answer.substr(tokens[b].begin, tokens[e - 1].end - tokens[b].begin));
  for (const scene::Scene* in : {static_cast<const scene::Scene*>(&among), &scene}) {
    Referents referents(*in, nullptr, lexicon);
    referents.set_among(question.candidates);
    // "the left", "the first": the same with "one".
    for (const std::string& phrase : {said, said + " one"}) {
      try {
        const Resolved r = referents.Resolve(phrase);
        if (!r.ids.empty()) return r.ids;
      } catch (const scene::InputError&) {
      }
    }
  }
  return std::nullopt;
}

}  // namespace placewise::language
