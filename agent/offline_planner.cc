#include <placewise/agent/offline_planner.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include <placewise/agent/tools.h>
#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::agent {
namespace {

using constraints::Constraint;
using constraints::Relation;
using language::Action;
using language::GoalItem;

// Attempts at one goal before giving up on it.
constexpr int kMostAttempts = 3;
// A blocker moved away from a place goes at least this far from it.
constexpr double kClearOfPoint = 0.15;

std::string ConstraintsJson(const std::vector<Constraint>& constraints) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const Constraint& c : constraints)
    list.push_back(nlohmann::ordered_json::parse(constraints::WriteConstraint(c)));
  return list.dump();
}

std::string CheckInput(const GoalItem& goal) {
  nlohmann::ordered_json out;
  out["object"] = goal.object;
  out["constraints"] = nlohmann::ordered_json::parse(ConstraintsJson(goal.constraints));
  return out.dump();
}

std::string Key(const GoalItem& goal) { return goal.object + "|" + ConstraintsJson(goal.constraints); }

std::string Describe(const std::vector<Constraint>& constraints) {
  std::vector<std::string> parts;
  for (const Constraint& c : constraints) parts.push_back(constraints::Describe(c));
  return parts.empty() ? "anywhere free" : scene::JoinList(parts);
}

std::string Position(const scene::Object& o) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "(%.2f, %.2f)", o.position.x(), o.position.y());
  return buffer;
}

// The table with the held object back where it was taken from: tasks see every object.
scene::Scene WithHeldBack(const scene::Scene& scene) {
  scene::Scene view = scene;
  if (view.held) {
    view.objects.push_back(*view.held);
    view.held.reset();
  }
  return view;
}

std::string Sentence(std::string text) {
  while (!text.empty() && (text.back() == '.' || text.back() == ' ')) text.pop_back();
  if (!text.empty()) text[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(text[0])));
  return text + ".";
}

bool Fixed(const language::Frame& f) { return f.task.empty(); }

// What the offline planner can do, for a command it does not understand.
std::string Capabilities() {
  std::vector<std::string> tasks;
  for (const language::TaskSpec& t : language::TaskLibrary::Builtin().tasks()) tasks.push_back(t.name);
  return "I can pick up, place, move, give, swap and put down objects (e.g. \"place the banana on "
         "the plate\", \"give me the apple\", \"move the mug a bit to the left\"), do several in "
         "order (\"first …, then …\"), and " + scene::JoinList(tasks);
}

}  // namespace

PolicyReply OfflinePolicy::Reply(const std::string& thought, const std::string& action,
                                 const std::string& input, Asked asked) {
  asked_ = std::move(asked);
  PolicyReply reply;
  reply.text = thought + "\nAction: " + action + "\nAction Input: " + input;
  return reply;
}

PolicyReply OfflinePolicy::Finish(const std::string& thought, const std::string& answer) {
  asked_ = {};
  PolicyReply reply;
  reply.text = thought + "\nFinal Answer: " + answer;
  return reply;
}

PolicyReply OfflinePolicy::Refuse(const std::string& thought, const std::string& reason,
                                  const std::string& code) {
  PolicyReply reply = Finish(thought, std::string(kRefusal) + " " + Sentence(reason) +
                                          (done_.empty() ? "" : " Before that, I " +
                                                                    scene::JoinList(done_) + "."));
  reply.reason = code;
  return reply;
}

PolicyReply OfflinePolicy::RefuseEmptyHanded(const std::string& reason, const std::string& code) {
  if (belief_.held) {
    failure_ = reason;
    failure_code_ = code.empty() ? "infeasible" : code;
    Asked asked;
    asked.what = Asked::What::kRelease;
    asked.object = belief_.held->id;
    return Reply("That cannot be done. I put " + belief_.held->id + " down rather than keep "
                 "holding it.", "release_object", "", asked);
  }
  return Refuse("That cannot be done.", reason, code.empty() ? "infeasible" : code);
}

void OfflinePolicy::Observe(const Step& step) {
  if (!step.facts) return;
  const ToolFacts& facts = *step.facts;
  if (facts.table) belief_ = *facts.table;
  if (facts.object && step.ok) {
    const scene::Object& o = *facts.object;
    std::erase_if(belief_.objects, [&](const scene::Object& x) { return x.id == o.id; });
    if (belief_.held && belief_.held->id == o.id) belief_.held.reset();
    if (facts.held) {
      belief_.held = o;
    } else {
      belief_.objects.push_back(o);
    }
  }
}

std::vector<GoalItem> OfflinePolicy::GoalsOf(std::size_t index) const {
  const language::Frame& f = parse_.frames[index];
  if (Fixed(f)) return f.goals;
  const scene::Scene view = WithHeldBack(belief_);
  language::TaskGoals goals =
      language::TaskLibrary::Builtin().Goals(f.task, f.objects, f.side, view);
  // The held object's own goal first.
  if (belief_.held) {
    std::stable_partition(goals.items.begin(), goals.items.end(),
                          [&](const GoalItem& g) { return g.object == belief_.held->id; });
  }
  return goals.items;
}

bool OfflinePolicy::Satisfied(const GoalItem& goal) const {
  if (!belief_.Find(goal.object)) return false;
  try {
    return constraints::HoldsInScene(belief_,
                                     constraints::ConstraintSet::For(goal.object, goal.constraints));
  } catch (const scene::InputError&) {
    return false;
  }
}

namespace {

// What the scene says holds by less than this may not hold on the table: with a centimetre of
// detector noise on each of two objects, a relation reads up to 3 cm better than it is. A
// direction or a distance that holds by less is placed anyway (where the solver puts it, with
// room to spare), because the user asked for it. Supports, containers and points are not: an apple in a
// small bowl lies near its rim however well it was placed, and `at` is a tolerance already.
constexpr double kConfidentMargin = 0.03;

bool NeedsRoomToSpare(const constraints::Constraint& c) {
  if (!c.required || c.negated) return false;
  switch (c.relation) {
    case constraints::Relation::kOnTopOf:
    case constraints::Relation::kInside:
    case constraints::Relation::kAt:
      return false;
    default:
      return true;
  }
}

}  // namespace

bool OfflinePolicy::Done(const GoalItem& goal) const {
  if (!Satisfied(goal)) return false;
  if (std::find(settled_.begin(), settled_.end(), goal.object) != settled_.end()) return true;
  try {
    for (const constraints::ConstraintCheck& check : constraints::CheckInScene(
             belief_, constraints::ConstraintSet::For(goal.object, goal.constraints))) {
      if (NeedsRoomToSpare(check.constraint) && check.margin < kConfidentMargin) return false;
    }
  } catch (const scene::InputError&) {
    return false;
  }
  return true;
}

bool OfflinePolicy::Loosen(const GoalItem& goal) {
  if (frame_ >= parse_.frames.size()) return false;
  for (GoalItem& g : parse_.frames[frame_].goals) {
    if (Key(g) != Key(goal) || g.otherwise.empty()) continue;
    g.constraints = std::move(g.otherwise);
    g.otherwise.clear();
    return true;
  }
  return false;
}

bool OfflinePolicy::Full(const GoalItem& goal) {
  if (frame_ >= parse_.frames.size()) return false;
  language::Frame& frame = parse_.frames[frame_];
  if (frame.action != language::Action::kFill || frame.container.empty()) return false;
  const bool some_in = std::any_of(frame.goals.begin(), frame.goals.end(), [&](const GoalItem& g) {
    return Key(g) != Key(goal) && Satisfied(g);
  });
  if (!some_in) return false;
  std::erase_if(frame.goals, [&](const GoalItem& g) { return Key(g) == Key(goal); });
  parse_.notes.push_back(frame.container + " is full: " + goal.object + " did not fit");
  return true;
}

std::string OfflinePolicy::NotesText() const {
  if (parse_.notes.empty()) return "";
  std::string out;
  for (const std::string& n : parse_.notes) out += (out.empty() ? "" : "; ") + n;
  return " (" + Sentence(out).substr(0, Sentence(out).size() - 1) + ".)";
}

std::string OfflinePolicy::Summary() const {
  if (done_.empty()) return "Nothing needed doing: it already was so." + NotesText();
  return "I " + scene::JoinList(done_) + "." + NotesText();
}

PolicyReply OfflinePolicy::Next(const Episode& episode) {
  if (episode.steps.empty()) {
    *this = OfflinePolicy{};
    Asked asked;
    asked.what = Asked::What::kList;
    return Reply("I need to see which objects are on the table.", "get_object_list", "", asked);
  }
  Observe(episode.steps.back());
  return Act(episode);
}

PolicyReply OfflinePolicy::Act(const Episode& episode) {
  const Step& last = episode.steps.back();
  const ToolFacts* facts = last.facts.get();
  switch (asked_.what) {
    case Asked::What::kList: {
      static const language::Discourse kNone;
      parse_ = language::ParseCommand(episode.command, belief_,
                                      episode.discourse ? *episode.discourse : kNone);
      if (episode.discourse) {
        for (const std::string& id : parse_.Mentioned()) episode.discourse->Mention(id);
        for (const language::Frame& f : parse_.frames) {
          if (f.objects.size() > 1) episode.discourse->last_group = f.objects;
          if (!f.destination.empty()) episode.discourse->last_destination = f.destination;
          // What a next command may leave out: a move of named objects, not a task.
          if (f.task.empty() && (!f.destination.empty() || f.to_user)) {
            episode.discourse->last_action = f.action;
            episode.discourse->last_to_user = f.to_user;
          }
        }
        episode.discourse->pending.reset();
        if (parse_.question) {
          episode.discourse->pending = language::Discourse::Pending{episode.command, *parse_.question};
        }
      }
      if (parse_.question) {
        Asked asked;
        asked.what = Asked::What::kAsk;
        return Reply("The command does not say enough to act on; I ask rather than guess.",
                     kAskUser, parse_.question->text, asked);
      }
      if (parse_.refusal != language::Refusal::kNone) {
        const bool understood = parse_.refusal != language::Refusal::kNotUnderstood;
        return Refuse(understood ? "The command asks for what I cannot do."
                                 : "I do not understand the command.",
                      understood ? parse_.reason : parse_.reason + ". " + Capabilities(),
                      language::RefusalCode(parse_.refusal));
      }
      break;
    }
    case Asked::What::kCheck: {
      const PlacementCheck* check = facts && facts->check ? &*facts->check : nullptr;
      if (!check) return RefuseEmptyHanded(last.observation, "infeasible");
      const bool holding = belief_.held && belief_.held->id == asked_.goal.object;
      if (check->verdict == PlacementCheck::Verdict::kFits) {
        if (holding) {
          // There is room, and the arm still could not put it there.
          return RefuseEmptyHanded(failure_.empty() ? last.observation : failure_, "infeasible");
        }
        checked_.insert(Key(asked_.goal));
        break;
      }
      // No room where it was said: the looser place the words also mean ("next to the peach"
      // on the table when the plate the peach lies on is full).
      if (!asked_.detour && !asked_.goal.otherwise.empty() && Loosen(asked_.goal)) break;
      // "fill the bowl with fruit": filled as far as it goes, the rest stays out.
      if (!asked_.detour && Full(asked_.goal)) break;
      if (check->verdict == PlacementCheck::Verdict::kNever)
        return RefuseEmptyHanded(check->reason, check->code);
      const language::Frame* frame = frame_ < parse_.frames.size() ? &parse_.frames[frame_] : nullptr;
      const bool kept = std::find(parse_.keep.begin(), parse_.keep.end(), check->blocker) !=
                        parse_.keep.end();
      // A blocker already in or on the holder the goal wants things in (the orange in the bowl
      // the banana should join "with the other fruit") stays, unless a goal of the command puts
      // it back: moving it out for good would undo what the command asks.
      GoalItem as_goal = asked_.goal;
      as_goal.object = check->blocker;
      const bool holds = std::any_of(
          asked_.goal.constraints.begin(), asked_.goal.constraints.end(), [](const Constraint& c) {
            return !c.negated && (c.relation == Relation::kInside || c.relation == Relation::kOnTopOf);
          });
      bool put_back = false;
      if (frame && holds) {
        for (const GoalItem& g : GoalsOf(frame_)) put_back = put_back || g.object == check->blocker;
      }
      const bool belongs = holds && !put_back && !check->blocker.empty() && Satisfied(as_goal);
      const bool may_move = frame && !frame->keep_others && !kept && !belongs &&
                            !check->blocker.empty() &&
                            std::find(settled_.begin(), settled_.end(), check->blocker) ==
                                settled_.end() &&
                            room_tries_ < 2 && !asked_.detour;
      if (!may_move) {
        std::string why = check->reason;
        if (frame && (frame->keep_others || kept) && !check->blocker.empty())
          why += " (" + check->blocker + " is in the way, and you asked me not to touch " +
                 (kept ? check->blocker : std::string("anything else")) + ")";
        return RefuseEmptyHanded(why, check->code.empty() ? "infeasible" : check->code);
      }
      ++room_tries_;
      GoalItem away;
      away.object = check->blocker;
      const auto at = std::find_if(asked_.goal.constraints.begin(), asked_.goal.constraints.end(),
                                   [](const Constraint& c) {
                                     return c.relation == Relation::kAt && !c.negated;
                                   });
      if (at != asked_.goal.constraints.end()) {
        away.constraints = {Constraint::At(at->point, kClearOfPoint).Not()};
      } else if (!check->anchor.empty()) {
        away.constraints = {Constraint::Relative(Relation::kFarFrom, {check->anchor})};
      } else {
        away.constraints = {Constraint::InRegion(constraints::Region::kAnywhere)};
      }
      detour_.push_back(away);
      checked_.insert(Key(away));  // the check that found it said where it can go
      if (holding) {
        Asked asked;
        asked.what = Asked::What::kRelease;
        asked.object = belief_.held->id;
        return Reply("There is no room because " + check->blocker + " is in the way. I put " +
                         belief_.held->id + " down and move " + check->blocker + " first.",
                     "release_object", "", asked);
      }
      break;
    }
    case Asked::What::kPick:
      if (!last.ok) return RefuseEmptyHanded(last.observation, facts ? facts->code : "");
      break;
    case Asked::What::kPlace:
      if (!last.ok) {
        if (asked_.detour) return RefuseEmptyHanded(last.observation, facts ? facts->code : "");
        // Would moving something make room? The check says, for the object in the hand.
        failure_ = last.observation;
        if (facts && facts->code == "off_table") return RefuseEmptyHanded(last.observation, "off_table");
        Asked asked = asked_;
        asked.what = Asked::What::kCheck;
        return Reply("That did not work. I check whether moving something would make room.",
                     "check_placement", CheckInput(asked_.goal), asked);
      }
      failure_.clear();
      if (asked_.detour) {
        done_.push_back("moved " + asked_.object + " out of the way");
        if (!detour_.empty()) detour_.erase(detour_.begin());
      } else {
        const bool to_user = frame_ < parse_.frames.size() && parse_.frames[frame_].to_user;
        done_.push_back(to_user ? "put " + asked_.object + " in front of you (" +
                                      Describe(asked_.goal.constraints) + ")"
                                : "placed " + asked_.object + " " +
                                      Describe(asked_.goal.constraints));
        if (!asked_.goal.transient) settled_.push_back(asked_.object);
        if (frame_ < parse_.frames.size() && Fixed(parse_.frames[frame_])) ++goal_;
      }
      break;
    case Asked::What::kRelease:
      if (last.ok && !asked_.object.empty()) done_.push_back("put " + asked_.object + " down");
      if (!failure_.empty()) {
        const std::string reason = failure_;
        const std::string code = failure_code_;
        failure_.clear();
        return Refuse("I have put it down; I cannot do the rest.", reason, code);
      }
      break;
    case Asked::What::kAsk:
    case Asked::What::kNone:
      break;
  }

  // The next action, from the goals and what the table holds now.
  auto act_on = [&](const GoalItem& goal, bool detour, const std::string& why) -> PolicyReply {
    Asked asked;
    asked.object = goal.object;
    asked.goal = goal;
    asked.detour = detour;
    if (belief_.held && belief_.held->id == goal.object) {
      asked.what = Asked::What::kPlace;
      return Reply(why + "I am holding " + goal.object + "; I place it " +
                       Describe(goal.constraints) + ".",
                   "place_object", ConstraintsJson(goal.constraints), asked);
    }
    if (belief_.held) {
      asked.what = Asked::What::kRelease;
      asked.object = belief_.held->id;
      return Reply(why + "My hand holds " + belief_.held->id + "; I put it down first.",
                   "release_object", "", asked);
    }
    if (!checked_.count(Key(goal))) {
      asked.what = Asked::What::kCheck;
      return Reply(why + "Before lifting " + goal.object + ", I check that it can go " +
                       Describe(goal.constraints) + ".",
                   "check_placement", CheckInput(goal), asked);
    }
    asked.what = Asked::What::kPick;
    return Reply(why + "To put " + goal.object + " " + Describe(goal.constraints) +
                     ", I first pick it up.",
                 "pick_object", goal.object, asked);
  };

  if (!detour_.empty()) {
    return act_on(detour_.front(), true, "To make room, " + detour_.front().object + " must go " +
                                             Describe(detour_.front().constraints) + ". ");
  }
  while (frame_ < parse_.frames.size()) {
    const language::Frame& f = parse_.frames[frame_];
    if (f.action == Action::kShow) {
      for (const std::string& id : f.objects) {
        const scene::Object* o = belief_.Find(id);
        if (o) {
          done_.push_back("found " + id + " at " + Position(*o) + ", " + WhereItRests(belief_, *o));
        } else if (belief_.held && belief_.held->id == id) {
          done_.push_back("have " + id + " in my hand");
        }
      }
      ++frame_;
      continue;
    }
    if (f.action == Action::kPick) {
      if (f.objects.size() > 1) {
        return RefuseEmptyHanded("I have one hand: I can hold one object at a time (" +
                                     scene::JoinList(f.objects) + " are several)",
                                 "infeasible");
      }
      const std::string& id = f.objects.front();
      if (belief_.held && belief_.held->id == id) {
        if (asked_.what == Asked::What::kPick) done_.push_back("picked up " + id);
        ++frame_;
        continue;
      }
      if (belief_.held) {
        Asked asked;
        asked.what = Asked::What::kRelease;
        asked.object = belief_.held->id;
        return Reply("My hand holds " + belief_.held->id + "; I put it down first.",
                     "release_object", "", asked);
      }
      Asked asked;
      asked.what = Asked::What::kPick;
      asked.object = id;
      return Reply("I pick up " + id + ".", "pick_object", id, asked);
    }
    if (f.action == Action::kRelease) {
      if (belief_.held) {
        Asked asked;
        asked.what = Asked::What::kRelease;
        asked.object = belief_.held->id;
        return Reply("I put down what I am holding.", "release_object", "", asked);
      }
      ++frame_;
      continue;
    }
    if (f.action == Action::kReturn && f.goals.empty()) {
      return Refuse("I do not know where it was.",
                    "I do not know where " + scene::JoinList(f.objects) +
                        " stood before: nothing has moved it in this session",
                    "not_understood");
    }
    const std::vector<GoalItem> goals = GoalsOf(frame_);
    const GoalItem* next = nullptr;
    if (Fixed(f)) {
      while (goal_ < goals.size() && !goals[goal_].transient && Done(goals[goal_])) ++goal_;
      if (goal_ < goals.size()) next = &goals[goal_];
    } else {
      for (const GoalItem& g : goals) {
        if (!Done(g)) {
          next = &g;
          break;
        }
      }
    }
    if (!next) {
      if (!Fixed(f)) {
        const language::TaskGoals task = language::TaskLibrary::Builtin().Goals(
            f.task, f.objects, f.side, WithHeldBack(belief_));
        if (!task.summary.empty()) {
          done_.push_back(task.summary +
                          (std::none_of(done_.begin(), done_.end(),
                                        [](const std::string& d) { return d.rfind("placed", 0) == 0; })
                               ? " (it already was so)"
                               : ""));
        }
      }
      ++frame_;
      goal_ = 0;
      continue;
    }
    // A goal picked up again and again (the arm drops it, the place keeps failing) is given up.
    const bool will_pick = !(belief_.held && belief_.held->id == next->object) && !belief_.held &&
                           checked_.count(Key(*next));
    if (will_pick && ++attempts_[Key(*next)] > kMostAttempts) {
      return RefuseEmptyHanded("I could not get " + next->object + " " +
                                   Describe(next->constraints) + ": " + last.observation,
                               "infeasible");
    }
    const std::string why =
        f.task.empty() ? ""
                       : "To " + f.task + ", " + next->object + " must be " +
                             Describe(next->constraints) + ". ";
    return act_on(*next, false, why);
  }
  return Finish("I now know the final answer.", Summary());
}

}  // namespace placewise::agent
