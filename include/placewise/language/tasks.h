// Tasks as data: the task library (language/data/tasks.json) of declarative goal templates —
// make a bowl of fruits, create a citrus display, prepare breakfast, set the table, stack up the
// dishes, make a salty snack, clear the table, put everything away — each recognised by what
// people say, parameterised by the objects the user names, and turned into goals over the scene
// as it is now (the planner asks again after every step, so the goals follow what happened).
//
//   const TaskLibrary& tasks = TaskLibrary::Builtin();
//   std::optional<std::string> task = tasks.TaskIn(tokens, 0, tokens.size());  // "prepare breakfast"
//   TaskGoals goals = tasks.Goals(*task, {}, "", scene);   // goals.items, goals.refusal
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/language/text.h>
#include <placewise/scene/scene.h>

namespace placewise::language {

// One object and where it should be.
struct GoalItem {
  std::string object;
  std::vector<constraints::Constraint> constraints;
  // A step on the way that need not hold at the end (where a swap parks an object first).
  bool transient = false;
  // A looser place, taken when the first has no room: "next to the peach" said of a peach on a
  // plate is on the plate beside it, or beside the plate's peach on the table when the plate is
  // full. Empty: none.
  std::vector<constraints::Constraint> otherwise;
};

struct TaskGoals {
  std::vector<GoalItem> items;  // in the order to do them, satisfied ones included
  std::string refusal;          // why the scene cannot have the task done ("there is no bowl")
  std::string summary;          // "made a bowl of fruits in 024_bowl"
};

struct TaskSpec {
  std::string name;               // "make a bowl of fruits"
  std::vector<std::string> says;  // "bowl of fruit", "fruit bowl", ...
};

// A stack of `objects`: the largest flat top at the bottom, each next one on the one below, or
// inside it when that is a container whose opening it fits. What fits nowhere is left out and
// named in `refusal` ("bowl_2 does not fit inside bowl_1 ..."); with fewer than two in the
// stack, `items` is empty.
TaskGoals StackGoals(std::vector<const scene::Object*> objects);

class TaskLibrary {
 public:
  static const TaskLibrary& Builtin();
  // Throws scene::InputError naming the field of a malformed document.
  explicit TaskLibrary(std::string_view json);

  const std::vector<TaskSpec>& tasks() const { return specs_; }
  // The task whose phrase appears in tokens [begin, end) (the longest phrase wins), if any.
  std::optional<std::string> TaskIn(const Tokens& tokens, std::size_t begin,
                                    std::size_t end) const;
  // The goals of `task` on `scene`: `named` objects fill the role the task marks (the fruits of a
  // bowl of fruits, the items to clear), `side` a side region in the robot's frame
  // ("right_side") where it takes one (empty: the task's own side, in the user's frame).
  TaskGoals Goals(const std::string& task, const std::vector<std::string>& named,
                  const std::string& side, const scene::Scene& scene) const;

 private:
  struct Template;
  std::vector<TaskSpec> specs_;
  std::shared_ptr<const std::vector<Template>> templates_;
};

}  // namespace placewise::language
