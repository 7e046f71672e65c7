// The location grammar's lowering: parsed clauses (location_ast.h) → the constraint language.
#include <algorithm>
#include <cmath>

#include <placewise/language/location.h>
#include <placewise/scene/names.h>
#include "language/location_ast.h"

namespace placewise::language::internal {
namespace {

using constraints::Constraint;
using constraints::ConstraintSet;
using constraints::Frame;
using constraints::Limits;
using constraints::Region;
using constraints::Relation;
using constraints::Thresholds;

// A stated distance holds within this: "30 cm to the left of the plate" means a gap of 27 to 33
// cm (10 %), and never less than 2 cm either way.
constexpr double kDistanceTolerance = 0.10;
constexpr double kLeastTolerance = 0.02;

// A constraint on its way out, with what the viewpoint and distance steps need to know.
struct Item {
  Constraint constraint;
  bool frame_sensitive = false;            // a direction or side region without its own viewpoint
  std::optional<Relation> bare_direction;  // "on the left" with no reference
  bool takes_distance = false;
  bool has_distance = false;
};

struct Lowered {
  std::vector<Item> items;
  const Clause* clause = nullptr;
};

std::string Quoted(const std::string& text) { return "\"" + text + "\""; }

Relation DirectionRelation(Prep prep) {
  switch (prep) {
    case Prep::kLeft:
      return Relation::kLeftOf;
    case Prep::kRight:
      return Relation::kRightOf;
    case Prep::kFront:
      return Relation::kInFrontOf;
    default:
      return Relation::kBehind;
  }
}

Region DirectionRegion(Prep prep) {
  switch (prep) {
    case Prep::kLeft:
      return Region::kLeftSide;
    case Prep::kRight:
      return Region::kRightSide;
    case Prep::kFront:
      return Region::kFrontSide;
    default:
      return Region::kBackSide;
  }
}

// "on the bowl" means in it, "in the plate" means on it.
Relation SupportOrContainer(Prep prep, const scene::Object& object) {
  if (prep == Prep::kIn) {
    return object.is_container() || !object.is_support() ? Relation::kInside : Relation::kOnTopOf;
  }
  return object.is_support() || !object.is_container() ? Relation::kOnTopOf : Relation::kInside;
}

Item RegionItem(Region region, Frame frame, bool sensitive,
                std::optional<Relation> bare = std::nullopt) {
  Item item;
  item.constraint.relation = Relation::kInRegion;
  item.constraint.region = region;
  const bool sided = region != Region::kCenter && region != Region::kAnywhere;
  item.constraint.frame = sided ? frame : Frame::kRobot;
  item.frame_sensitive = sided && sensitive;
  item.bare_direction = bare;
  return item;
}

Item RelationItem(Relation relation, std::vector<std::string> ids, Frame frame, bool sensitive) {
  Item item;
  item.constraint.relation = relation;
  item.constraint.reference = std::move(ids);
  item.constraint.frame = IsDirectional(relation) ? frame : Frame::kRobot;
  item.frame_sensitive = IsDirectional(relation) && sensitive;
  return item;
}

std::string Names(const Target& target) {
  switch (target.kind) {
    case Target::Kind::kTable:
      return "the table";
    case Target::Kind::kPerson:
      return "a person";
    case Target::Kind::kObjects:
      break;
  }
  return std::to_string(target.ids.size()) +
         (target.ids.size() == 1 ? " object (" : " objects (") + scene::JoinList(target.ids) + ")";
}

// A distance that was said sets the gap the relation must keep: exactly (within the tolerance),
// at most or at least.
void ApplyDistance(Item& item, const Quantity& q, const std::string& said,
                   const LoweringContext& context) {
  Constraint& c = item.constraint;
  const Limits defaults = LimitsOf(c);
  Thresholds& t = c.thresholds;
  const double d = q.metres;
  const std::string distance = Quoted(context.quote(q.begin, q.end));
  switch (q.bound) {
    case Bound::kExact: {
      const double tolerance = std::max(kLeastTolerance, kDistanceTolerance * d);
      if (c.relation == Relation::kFarFrom) c.relation = Relation::kNear;  // a band, not a floor
      t.gap = d;
      t.min_gap = std::max(0.0, d - tolerance);
      t.max_gap = d + tolerance;
      break;
    }
    case Bound::kAtMost:
      if (c.relation == Relation::kFarFrom) {
        throw PhraseError(distance + " contradicts " + Quoted(said) +
                          " — say e.g. \"within 20 cm of the plate\"");
      }
      if (d <= 0.0) throw PhraseError(distance + ": the largest distance must be more than 0");
      t.max_gap = d;
      break;
    case Bound::kAtLeast:
      t.min_gap = d;
      if (defaults.max_gap > 0.0 && defaults.max_gap < d + kLeastTolerance) {
        // "at least 30 cm to the left of": a direction keeps its axis, no longer its reach.
        t.max_gap = d + std::max(defaults.max_gap, 0.25);
      }
      break;
  }
  item.has_distance = true;
}

PhraseError NeedsObject(const Quantity& q, const LoweringContext& context) {
  return PhraseError(Quoted(context.quote(q.begin, q.end)) +
                     " needs an object to measure from — e.g. \"10 cm to the left of the plate\"");
}

// A relation form with its reference (or none) and distance (or none).
// The object a place is about, standing on the table; one in the hand is no place to put
// anything yet.
const scene::Object* OnTable(const LoweringContext& context, const std::string& id) {
  if (const scene::Object* o = context.scene->Find(id)) return o;
  if (context.scene->held && context.scene->held->id == id)
    throw PhraseError(id + " is in the hand, not on the table: put it down first");
  throw PhraseError("'" + id + "' is not in the scene");
}

std::vector<Item> LowerForm(const Clause& clause, const LoweringContext& context) {
  std::vector<Item> items;
  const std::string said = context.quote(clause.begin, clause.end);
  const Frame frame = clause.owner.value_or(Frame::kRobot);
  const bool sensitive = !clause.owner.has_value();
  const Target* target = clause.target ? &*clause.target : nullptr;
  const bool table = target && target->kind == Target::Kind::kTable;
  const bool person = target && target->kind == Target::Kind::kPerson;
  const std::optional<Quantity>& q = clause.distance;
  auto no_distance = [&] {
    if (q) {
      throw PhraseError(
          Quoted(context.quote(q->begin, q->end)) + " does not apply to " + Quoted(said) +
          ": distances go with directions and nearness, e.g. \"10 cm to the left of the plate\"");
    }
  };
  auto add = [&](Item item) { items.push_back(std::move(item)); };
  switch (clause.prep) {
    case Prep::kLeft:
    case Prep::kRight:
    case Prep::kFront:
    case Prep::kBack: {
      if (!target || table) {
        if (q) throw NeedsObject(*q, context);
        std::optional<Relation> bare;
        if (!target && sensitive) bare = DirectionRelation(clause.prep);
        add(RegionItem(DirectionRegion(clause.prep), frame, sensitive, bare));
      } else if (person) {
        no_distance();
        if (clause.prep == Prep::kBack) {
          throw OffTableError(Quoted(said) +
                              " is off the table — try \"in front of me\" or \"at the back of "
                              "the table\"");
        }
        add(RegionItem(DirectionRegion(clause.prep), target->person, false));
      } else {
        Item item = RelationItem(DirectionRelation(clause.prep), target->ids, frame, sensitive);
        item.takes_distance = true;
        if (q) ApplyDistance(item, *q, said, context);
        add(std::move(item));
      }
      break;
    }
    case Prep::kNextTo:
    case Prep::kNear:
    case Prep::kFar: {
      if (table) {
        if (clause.prep == Prep::kFar) {
          throw PhraseError(Quoted(said) +
                            ": everything is on the table — try \"far from the plate\" or \"at "
                            "the back of the table\"");
        }
        no_distance();
        add(RegionItem(Region::kAnywhere, Frame::kRobot, false));
      } else if (person) {
        // Near a person is their side of the table, far from them the other side.
        no_distance();
        add(RegionItem(clause.prep == Prep::kFar ? Region::kBackSide : Region::kFrontSide,
                       target->person, false));
      } else if (target) {
        const Relation relation =
            clause.prep == Prep::kNextTo
                ? Relation::kNextTo
                : (clause.prep == Prep::kNear ? Relation::kNear : Relation::kFarFrom);
        Item item = RelationItem(relation, target->ids, Frame::kRobot, false);
        item.takes_distance = true;
        if (q) ApplyDistance(item, *q, said, context);
        add(std::move(item));
      }
      break;
    }
    case Prep::kOn:
    case Prep::kIn:
    case Prep::kMiddle: {
      no_distance();
      if (!target || table) {
        add(RegionItem(clause.prep == Prep::kMiddle ? Region::kCenter : Region::kAnywhere,
                       Frame::kRobot, false));
      } else if (person) {
        throw PhraseError(Quoted(said) +
                          ": a person is not a place on the table — try \"in front of me\"");
      } else if (target->ids.size() == 1) {
        const scene::Object& object = *OnTable(context, target->ids.front());
        // "in the plate", "into the plate" are on it; "inside" it asks for a container.
        const std::string word = said.substr(0, said.find(' '));
        if (!clause.negated && !object.is_container() && (word == "inside" || word == "Inside")) {
          throw NotAContainerError(object.id + " is not a container: nothing goes " + word +
                                   " it (it can go on top of it, or next to it)");
        }
        add(RelationItem(SupportOrContainer(clause.prep, object), target->ids, Frame::kRobot,
                         false));
      } else if (clause.negated && clause.prep != Prep::kMiddle) {
        // "except on the plates": on none of them.
        for (const std::string& id : target->ids) {
          const scene::Object& object = *OnTable(context, id);
          add(RelationItem(SupportOrContainer(clause.prep, object), {id}, Frame::kRobot, false));
        }
      } else if (clause.prep == Prep::kMiddle) {
        // The middle of two objects is between them; of more, among them.
        add(RelationItem(target->ids.size() == 2 ? Relation::kBetween : Relation::kNear,
                         target->ids, Frame::kRobot, false));
      } else {
        throw PhraseError(Quoted(said) + ": " + (clause.prep == Prep::kOn ? "on" : "in") +
                          " takes one object, but " + Quoted(target->phrase) + " names " +
                          scene::JoinList(target->ids) + " — name one of them");
      }
      break;
    }
    case Prep::kAnywhere:
      no_distance();
      add(RegionItem(Region::kAnywhere, Frame::kRobot, false));
      break;
    case Prep::kTo: {
      no_distance();
      if (!target || table) {
        add(RegionItem(Region::kAnywhere, Frame::kRobot, false));
      } else if (person) {
        // "to me": the person's side of the table.
        add(RegionItem(Region::kFrontSide, target->person, false));
      } else if (target->ids.size() == 1) {
        const scene::Object& object = *OnTable(context, target->ids.front());
        if (object.is_support() || object.is_container()) {
          add(RelationItem(SupportOrContainer(Prep::kOn, object), target->ids, Frame::kRobot,
                           false));
        } else {
          add(RelationItem(Relation::kNextTo, target->ids, Frame::kRobot, false));
        }
      } else {
        // "to the fruits": among them.
        add(RelationItem(Relation::kNear, target->ids, Frame::kRobot, false));
      }
      break;
    }
    case Prep::kBetween:
      throw PhraseError(Quoted(said) + ": between needs two references");
  }
  return items;
}

std::vector<Item> LowerBetween(const Clause& clause, const LoweringContext& context) {
  const std::string said = context.quote(clause.begin, clause.end);
  const Target& b = *clause.target;
  if (!clause.second) {
    if (b.kind != Target::Kind::kObjects || b.ids.size() != 2) {
      throw PhraseError(Quoted(said) + ": between needs two references, but " + Quoted(b.phrase) +
                        " names " + Names(b) + " — say e.g. \"between the apple and the orange\"");
    }
    return {RelationItem(Relation::kBetween, b.ids, Frame::kRobot, false)};
  }
  const Target& c = *clause.second;
  for (const Target* t : {&b, &c}) {
    if (t->kind != Target::Kind::kObjects || t->ids.size() != 1) {
      throw PhraseError(Quoted(said) +
                        ": between needs two references, single objects on the table, but " +
                        Quoted(t->phrase) + " names " + Names(*t));
    }
  }
  if (b.ids.front() == c.ids.front()) {
    throw PhraseError(Quoted(said) + ": between needs two references, but both name " +
                      b.ids.front());
  }
  return {RelationItem(Relation::kBetween, {b.ids.front(), c.ids.front()}, Frame::kRobot, false)};
}

// "10 cm from the plate": near within the distance, far from at least it.
std::vector<Item> LowerDistanceFrom(const Clause& clause, const LoweringContext& context) {
  const std::string said = context.quote(clause.begin, clause.end);
  const Target& target = *clause.target;
  if (target.kind != Target::Kind::kObjects) {
    throw PhraseError(Quoted(said) +
                      ": distances are measured from objects — e.g. \"10 cm from the plate\"");
  }
  const Quantity& q = *clause.distance;
  Item item = RelationItem(q.bound == Bound::kAtLeast ? Relation::kFarFrom : Relation::kNear,
                           target.ids, Frame::kRobot, false);
  item.takes_distance = true;
  ApplyDistance(item, q, said, context);
  return {item};
}

std::vector<Item> LowerRegions(const Clause& clause) {
  std::vector<Item> items;
  for (Region r : clause.regions)
    items.push_back(RegionItem(r, clause.owner.value_or(Frame::kRobot), !clause.owner));
  return items;
}

std::vector<Item> LowerClause(const Clause& clause, const LoweringContext& context) {
  std::vector<Item> items;
  switch (clause.kind) {
    case Clause::Kind::kForm:
      items = LowerForm(clause, context);
      break;
    case Clause::Kind::kBetween:
      items = LowerBetween(clause, context);
      break;
    case Clause::Kind::kRegions:
      items = LowerRegions(clause);
      break;
    case Clause::Kind::kDistanceFrom:
      items = LowerDistanceFrom(clause, context);
      break;
    case Clause::Kind::kAnywhere:
      items.push_back(RegionItem(Region::kAnywhere, Frame::kRobot, false));
      break;
    case Clause::Kind::kDistance:
    case Clause::Kind::kViewpoint:
      break;
  }
  if (clause.negated) {
    for (Item& item : items) {
      if (item.constraint.relation == Relation::kInRegion &&
          item.constraint.region == Region::kAnywhere) {
        throw PhraseError(Quoted(context.quote(clause.begin, clause.end)) +
                          " leaves nowhere on the table");
      }
      item.constraint.negated = true;
    }
  }
  return items;
}

void ApplyViewpoint(Item& item, const Viewpoint& vp, const std::string& said) {
  if (!item.frame_sensitive) return;
  Constraint& c = item.constraint;
  if (vp.frame != Frame::kObject) {
    c.frame = vp.frame;
    return;
  }
  if (item.bare_direction) {
    if (vp.own) {
      throw PhraseError(Quoted(vp.said) + " needs an object for " + Quoted(said) +
                        " — e.g. \"to the left of the plate, in its own frame\"");
    }
    const bool negated = c.negated;
    c = Constraint{};
    c.relation = *item.bare_direction;
    c.reference = {vp.object_id};
    c.frame = Frame::kObject;
    c.negated = negated;
    return;
  }
  if (!IsDirectional(c.relation)) {
    throw PhraseError(Quoted(vp.said) +
                      " turns directions about an object; it does not apply to " + Quoted(said) +
                      " — e.g. \"to the left of the plate, relative to the plate\"");
  }
  if (c.reference.size() != 1) {
    throw PhraseError(Quoted(vp.said) + ": an object's frame needs one reference, but " +
                      Quoted(said) + " has " + std::to_string(c.reference.size()));
  }
  if (!vp.own && c.reference.front() != vp.object_id) {
    throw PhraseError(Quoted(vp.said) + " uses the axes of " + vp.object_id + ", but " +
                      Quoted(said) + " is relative to " + c.reference.front() +
                      " — an object's frame is that of the reference itself");
  }
  c.frame = Frame::kObject;
}

bool Standalone(const Clause& clause) {
  return clause.kind == Clause::Kind::kDistance || clause.kind == Clause::Kind::kViewpoint;
}

}  // namespace

bool TakesDistance(Prep prep) {
  return prep == Prep::kLeft || prep == Prep::kRight || prep == Prep::kFront ||
         prep == Prep::kBack || prep == Prep::kNextTo || prep == Prep::kNear || prep == Prep::kFar;
}

void CheckClause(const Clause& clause, const LoweringContext& context) {
  (void)LowerClause(clause, context);
}

ConstraintSet LowerLocation(const std::vector<Clause>& clauses, const LoweringContext& context) {
  std::vector<Lowered> lowered;
  for (const Clause& clause : clauses) lowered.push_back({LowerClause(clause, context), &clause});
  // A distance said on its own goes with the clause before it ("left of the plate, by 10 cm"), or
  // else the one after it.
  for (std::size_t i = 0; i < lowered.size(); ++i) {
    const Clause& alone = *lowered[i].clause;
    if (alone.kind != Clause::Kind::kDistance) continue;
    Item* target = nullptr;
    std::size_t owner = 0;
    auto find = [&](std::size_t j) {
      for (Item& item : lowered[j].items) {
        if (!target && item.takes_distance && !item.has_distance) {
          target = &item;
          owner = j;
        }
      }
    };
    for (std::size_t j = i; j-- > 0 && !target;) find(j);
    for (std::size_t j = i + 1; j < lowered.size() && !target; ++j) find(j);
    if (!target) throw NeedsObject(*alone.distance, context);
    ApplyDistance(*target, *alone.distance,
                  context.quote(lowered[owner].clause->begin, lowered[owner].clause->end), context);
  }
  // Viewpoints: one said on its own covers the location; one said with a clause covers that
  // clause, and the whole location when it is the only one.
  std::optional<Viewpoint> location_viewpoint;
  std::optional<Viewpoint> shared;
  bool agree = true;
  for (const Clause& clause : clauses) {
    if (!clause.viewpoint) continue;
    const bool standalone = Standalone(clause);
    std::optional<Viewpoint>& slot = standalone ? location_viewpoint : shared;
    if (slot && !slot->SameAs(*clause.viewpoint)) {
      if (standalone) {
        throw PhraseError("conflicting viewpoints: " + Quoted(slot->said) + " and " +
                          Quoted(clause.viewpoint->said));
      }
      agree = false;
    }
    slot = clause.viewpoint;
  }
  const std::optional<Viewpoint> fallback =
      location_viewpoint ? location_viewpoint : (agree ? shared : std::nullopt);
  for (Lowered& l : lowered) {
    const Clause& clause = *l.clause;
    const std::optional<Viewpoint>& vp =
        (!Standalone(clause) && clause.viewpoint) ? clause.viewpoint : fallback;
    if (!vp) continue;
    for (Item& item : l.items) ApplyViewpoint(item, *vp, context.quote(clause.begin, clause.end));
  }
  ConstraintSet set;
  set.object = context.object;
  for (const Lowered& l : lowered) {
    for (const Item& item : l.items) {
      if (std::find(set.constraints.begin(), set.constraints.end(), item.constraint) ==
          set.constraints.end()) {
        set.constraints.push_back(item.constraint);
      }
    }
  }
  // "anywhere" adds nothing to another constraint ("somewhere near the apple").
  if (set.constraints.size() > 1) {
    std::erase_if(set.constraints, [](const Constraint& c) {
      return c.relation == Relation::kInRegion && c.region == Region::kAnywhere && !c.negated;
    });
  }
  if (set.constraints.empty()) {
    throw PhraseError("no location in " + Quoted(context.text) + " — try a location such as " +
                      Quoted(context.example));
  }
  ValidateConstraintSet(set, *context.scene);
  return set;
}

}  // namespace placewise::language::internal
