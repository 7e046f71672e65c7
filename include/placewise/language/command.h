// The command grammar: what a person says to the robot → typed frames, one per thing to do,
// with the destination already in the constraint language. Nothing downstream reads English.
//
//   Discourse discourse;                       // what was said and done before, in a session
//   CommandParse parse = ParseCommand("could you put the pear on the plate and the plum in the "
//                                     "bowl, please", scene, discourse);
//   parse.frames[0].action == Action::kPlace; parse.frames[0].objects == {"016_pear"};
//   parse.frames[0].destination == {on_top_of 029_plate}
//   if (parse.question) ask(parse.question->text);          // "Which one: 013_apple or apple_2?"
//   if (parse.refusal != Refusal::kNone) refuse(parse.reason);   // "there is no knife on the table"
//
// It reads requests of every politeness ("would you mind", "I'd like the mug on the plate", "can I
// have the apple"), openers and closers, several sentences, recipients ("pass me", "over here"),
// the lexicon's verbs and phrasal verbs, coordination and ellipsis ("pear to the plate, plum to
// the bowl", "then the plum too"), pronouns and discourse ("it", "them", "the other one", "the
// same place", "back where it was"), superlatives, ordinals and comparisons ("the apple closest to
// the plate", "the second can from the left"), relative motion ("a bit to the left", "closer to
// me"), distances, negation ("not in the bowl", "don't touch anything else"), swaps, tasks and
// the seed's forms ("right to the banana", "similar to the banana in colour"). Typos resolve to
// the nearest name with a note; words that change nothing are skipped with a note.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/language/discourse.h>
#include <placewise/language/lexicon.h>
#include <placewise/language/tasks.h>
#include <placewise/scene/scene.h>

namespace placewise::language {

// Why a command cannot be done, from the most specific.
enum class Refusal {
  kNone,
  kMissingObject,      // it names something that is not on the table ("the knife")
  kOffTable,           // the place is off the table ("behind me", "on the floor", 30 cm past)
  kNotMovable,         // the table, the robot, a fixture
  kUnsupportedAction,  // not something the robot does: throw, pour, cut, open
  kUnsafe,             // it would damage something: smash, crush, break
  kInfeasible,         // no pose can satisfy it (too small, no room, not a support)
  kNotUnderstood,      // the words are not a command
};
const char* RefusalCode(Refusal refusal);  // "missing_object", ...; "" for kNone
std::optional<Refusal> RefusalNamed(std::string_view code);

// One thing to do.
struct Frame {
  Action action = Action::kPlace;
  std::vector<std::string> objects;  // ids, in the order to handle them
  // Where each object ends (the constraint language, for every object alike); empty for a pick,
  // a release, a swap or a task.
  std::vector<constraints::Constraint> destination;
  // What the destination loosens to when it has no room (GoalItem::otherwise); empty: nothing.
  std::vector<constraints::Constraint> otherwise;
  bool to_user = false;   // a recipient: it ends in front of the user
  std::string source;     // "from the bowl": where it is taken from ("" none)
  std::string container;  // kFill, kEmpty: the container the user named
  // A task of the library (TaskLibrary): its goals are asked for again after every step, over
  // the objects the user named (`objects`) and the side said (`side`: "right_side").
  std::string task;
  std::string side;
  // Every other frame's goals, computed when the command is read: one per object, in order (a
  // swap parks one object first: a transient goal).
  std::vector<GoalItem> goals;
  bool keep_others = false;  // "don't touch anything else": no make-room moves
  std::string said;          // the words of the clause
  std::string verb;          // the verb's lemma ("pick up", "put"); "" when none was said
};

struct CommandParse {
  std::vector<Frame> frames;
  std::vector<std::string> notes;  // "taking 'bananna' as 011_banana", "ignoring 'gently'"
  // Objects the user said not to touch ("don't move the plate"): never moved to make room.
  std::vector<std::string> keep;
  std::optional<Question> question;
  Refusal refusal = Refusal::kNone;
  std::string reason;  // the refusal's reason, for the user: "there is no knife on the table"

  bool ok() const { return !question && refusal == Refusal::kNone; }
  // Every object the frames name (objects and references), in order.
  std::vector<std::string> Mentioned() const;
};

struct CommandOptions {
  const Lexicon* lexicon = &Lexicon::Builtin();
  const TaskLibrary* tasks = &TaskLibrary::Builtin();
};

// Never throws for what a person says: an unknown word, a missing object or a place off the
// table is a note, a question or a refusal in the result. Throws scene::InputError only when the
// scene itself is unusable.
CommandParse ParseCommand(std::string_view command, const scene::Scene& scene,
                          const Discourse& discourse = {}, const CommandOptions& options = {});

// Resolves an answer to a pending question against its candidates ("the banana", "the left
// one", "011_banana", "both"): the ids it picks, or nothing when it is not an answer.
std::optional<std::vector<std::string>> ResolveAnswer(std::string_view answer,
                                                      const scene::Scene& scene,
                                                      const Question& question,
                                                      const CommandOptions& options = {});

}  // namespace placewise::language
