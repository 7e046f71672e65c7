#include <placewise/language/tasks.h>

#include <algorithm>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include <placewise/constraints/placement_problem.h>
#include <placewise/scene/error.h>
#include <placewise/scene/names.h>

namespace placewise::language {

// Embedded at build time (see language/CMakeLists.txt).
extern const std::string_view kTasksJson;

namespace {

using constraints::Constraint;
using constraints::Frame;
using constraints::Relation;
using nlohmann::json;
using scene::InputError;
using scene::Object;

struct Selector {
  std::string class_id;
  std::string category;
  std::string and_category;  // both categories
  std::string tag;
  bool all = false;  // every object on the table
};

struct Role {
  Selector select;
  std::optional<Selector> otherwise;  // when `select` finds nothing
  bool one = false;
  bool named = false;                  // filled by the objects the user names
  std::string resting;                 // "table": only what stands on the table itself
  int at_least = 1;
  std::string missing;                 // refusal when it finds nothing ("" = optional role)
  std::string too_few;
};

struct GoalSpec {
  enum class Kind { kEach, kEachButFirst, kStack };
  Kind kind = Kind::kEach;
  std::string role;
  Relation relation = Relation::kInRegion;
  std::string reference;  // a role
  std::string region;     // in_region; "{side}" takes the side
};

}  // namespace

struct TaskLibrary::Template {
  std::string name;
  std::vector<std::pair<std::string, Role>> roles;  // in the document's order
  std::vector<GoalSpec> goals;
  std::vector<GoalSpec> otherwise;  // when the `when` role is empty
  std::string when;
  std::vector<std::string> needs_one_of;
  std::string nothing;
  std::string order;
  std::string side = "left_side";
  std::string summary;
};

namespace {

Selector ParseSelector(const json& j, const std::string& field) {
  Selector s;
  s.class_id = j.value("class", "");
  s.category = j.value("category", "");
  s.and_category = j.value("and", "");
  s.tag = j.value("tag", "");
  s.all = j.value("all", false);
  if (s.class_id.empty() && s.category.empty() && s.tag.empty() && !s.all)
    throw InputError(field, "a role needs a class, a category, a tag or \"all\"");
  return s;
}

GoalSpec ParseGoal(const json& j, const std::string& field) {
  GoalSpec g;
  if (j.contains("stack")) {
    g.kind = GoalSpec::Kind::kStack;
    g.role = j.at("stack").get<std::string>();
    return g;
  }
  if (j.contains("each_but_first")) {
    g.kind = GoalSpec::Kind::kEachButFirst;
    g.role = j.at("each_but_first").get<std::string>();
  } else {
    g.role = j.at("each").get<std::string>();
  }
  const std::string relation = j.at("relation").get<std::string>();
  const auto parsed = constraints::RelationNamed(relation);
  if (!parsed) throw InputError(field + ".relation", "unknown relation \"" + relation + "\"");
  g.relation = *parsed;
  g.reference = j.value("reference", "");
  g.region = j.value("region", "");
  return g;
}

bool Matches(const Object& o, const Selector& s) {
  if (s.all) return true;
  if (!s.class_id.empty() && o.class_id != s.class_id) return false;
  if (!s.category.empty() && !o.HasCategory(s.category)) return false;
  if (!s.and_category.empty() && !o.HasCategory(s.and_category)) return false;
  if (!s.tag.empty() && std::find(o.tags.begin(), o.tags.end(), s.tag) == o.tags.end())
    return false;
  return true;
}

std::string Fill(std::string text, const std::map<std::string, std::string>& values) {
  for (const auto& [key, value] : values) {
    const std::string pattern = "{" + key + "}";
    for (std::size_t at = text.find(pattern); at != std::string::npos; at = text.find(pattern))
      text.replace(at, pattern.size(), value);
  }
  return text;
}

std::string SidePhrase(const std::string& region) {
  if (region == "right_side") return "right side";
  if (region == "front_side") return "front";
  if (region == "back_side") return "back";
  if (region == "center") return "centre";
  return "left side";
}

// Objects resting on others first, so that nothing is picked up from under another.
void TopFirst(std::vector<const Object*>& objects) {
  std::stable_sort(objects.begin(), objects.end(), [](const Object* a, const Object* b) {
    return a->position.z() > b->position.z();
  });
}

// The largest first (a container fills best that way), except that whatever rests on one of them
// goes before it.
void LargestFirst(const scene::Scene& scene, std::vector<const Object*>& objects) {
  std::stable_sort(objects.begin(), objects.end(), [](const Object* a, const Object* b) {
    return scene::Area(a->Footprint()) > scene::Area(b->Footprint());
  });
  std::vector<const Object*> out;
  const std::function<void(const Object*)> visit = [&](const Object* o) {
    if (std::find(out.begin(), out.end(), o) != out.end()) return;
    for (const std::string& id : scene.ObjectsOn(o->id)) {
      for (const Object* other : objects) {
        if (other->id == id) visit(other);
      }
    }
    out.push_back(o);
  };
  for (const Object* o : objects) visit(o);
  objects = out;
}

}  // namespace

const TaskLibrary& TaskLibrary::Builtin() {
  static const TaskLibrary library(kTasksJson);
  return library;
}

TaskLibrary::TaskLibrary(std::string_view text) {
  auto templates = std::make_shared<std::vector<Template>>();
  try {
    const json doc = json::parse(text);
    const json& tasks = doc.at("tasks");
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      const json& t = tasks[i];
      const std::string field = "tasks[" + std::to_string(i) + "]";
      Template tpl;
      tpl.name = t.at("name").get<std::string>();
      TaskSpec spec;
      spec.name = tpl.name;
      for (const json& phrase : t.at("says")) spec.says.push_back(phrase.get<std::string>());
      for (const auto& [name, r] : t.at("roles").items()) {
        Role role;
        role.select = ParseSelector(r, field + ".roles." + name);
        if (r.contains("else")) role.otherwise = ParseSelector(r.at("else"), field + ".roles." + name);
        role.one = r.value("one", false);
        role.named = r.value("named", false);
        role.resting = r.value("resting", "");
        role.at_least = r.value("at_least", 1);
        role.missing = r.value("missing", "");
        role.too_few = r.value("too_few", "");
        tpl.roles.emplace_back(name, role);
      }
      for (const json& g : t.at("goals")) tpl.goals.push_back(ParseGoal(g, field + ".goals"));
      for (const json& g : t.value("otherwise", json::array()))
        tpl.otherwise.push_back(ParseGoal(g, field + ".otherwise"));
      tpl.when = t.value("when", "");
      for (const json& n : t.value("needs_one_of", json::array()))
        tpl.needs_one_of.push_back(n.get<std::string>());
      tpl.nothing = t.value("nothing", "");
      tpl.order = t.value("order", "");
      tpl.side = t.value("side", "left_side");
      tpl.summary = t.value("summary", tpl.name);
      specs_.push_back(std::move(spec));
      templates->push_back(std::move(tpl));
    }
  } catch (const json::exception& e) {
    throw InputError("tasks", std::string("malformed task library: ") + e.what());
  }
  templates_ = std::move(templates);
}

std::optional<std::string> TaskLibrary::TaskIn(const Tokens& tokens, std::size_t begin,
                                               std::size_t end) const {
  std::optional<std::string> best;
  std::size_t best_length = 0;
  end = std::min(end, tokens.size());
  for (const TaskSpec& spec : specs_) {
    for (const std::string& phrase : spec.says) {
      std::vector<std::string> words = language::Words(phrase);
      if (words.size() <= best_length || words.empty()) continue;
      for (std::size_t i = begin; i + words.size() <= end; ++i) {
        bool match = true;
        for (std::size_t k = 0; k < words.size() && match; ++k) {
          const std::string& w = tokens[i + k].text;
          // "fruits" for "fruit": the singular and plural of a phrase's last word both read.
          match = !tokens[i + k].separator &&
                  (w == words[k] || (k + 1 == words.size() && (w == words[k] + "s" ||
                                                               w + "s" == words[k])));
        }
        if (match) {
          best = spec.name;
          best_length = words.size();
          break;
        }
      }
    }
  }
  return best;
}

TaskGoals TaskLibrary::Goals(const std::string& task, const std::vector<std::string>& named,
                             const std::string& side, const scene::Scene& scene) const {
  TaskGoals out;
  const auto tpl = std::find_if(templates_->begin(), templates_->end(),
                                [&](const Template& t) { return t.name == task; });
  if (tpl == templates_->end()) {
    out.refusal = "I do not know the task '" + task + "'";
    return out;
  }
  // Bind the roles.
  std::map<std::string, std::vector<const Object*>> bound;
  for (const auto& [name, role] : tpl->roles) {
    std::vector<const Object*> objects;
    if (role.named && !named.empty()) {
      for (const std::string& id : named) {
        if (const Object* o = scene.Find(id)) objects.push_back(o);
      }
    } else {
      for (const Object& o : scene.objects) {
        if (!Matches(o, role.select)) continue;
        if (role.resting == "table" && scene.RestingOn(o).kind != scene::Resting::Kind::kTable)
          continue;
        objects.push_back(&o);
      }
      if (objects.empty() && role.otherwise) {
        for (const Object& o : scene.objects) {
          if (Matches(o, *role.otherwise)) objects.push_back(&o);
        }
      }
    }
    if (objects.empty() && !role.missing.empty()) {
      out.refusal = role.missing;
      return out;
    }
    if (static_cast<int>(objects.size()) < role.at_least && !objects.empty()) {
      out.refusal = role.too_few.empty() ? role.missing : role.too_few;
      return out;
    }
    if (role.one && objects.size() > 1) objects.resize(1);
    bound[name] = objects;
  }
  if (!tpl->needs_one_of.empty()) {
    const bool any = std::any_of(tpl->needs_one_of.begin(), tpl->needs_one_of.end(),
                                 [&](const std::string& r) { return !bound[r].empty(); });
    if (!any) {
      out.refusal = tpl->nothing;
      return out;
    }
  }
  // The library's one convention: directions are the user's. A side the user said is read as
  // the grammar reads directions (the robot's, unless they said "my").
  const std::string region = side.empty() ? tpl->side : side;
  const Frame frame = Frame::kUser;
  const Frame side_frame = side.empty() ? Frame::kUser : Frame::kRobot;
  const std::vector<GoalSpec>& goals =
      (!tpl->when.empty() && bound[tpl->when].empty()) ? tpl->otherwise : tpl->goals;
  for (const GoalSpec& g : goals) {
    std::vector<const Object*> objects = bound[g.role];
    if (tpl->order == "largest_first") LargestFirst(scene, objects);
    if (tpl->order == "top_first") TopFirst(objects);
    if (g.kind == GoalSpec::Kind::kStack) {
      // What does not fit is left where it is; a stack of fewer than two is no stack.
      const TaskGoals stack = StackGoals(objects);
      if (stack.items.empty()) {
        out.refusal = stack.refusal;
        return out;
      }
      out.items.insert(out.items.end(), stack.items.begin(), stack.items.end());
      continue;
    }
    const std::vector<const Object*>& references = bound[g.reference];
    if (!g.reference.empty() && references.empty()) continue;  // an optional role is absent
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const Object* o = objects[i];
      if (g.kind == GoalSpec::Kind::kEachButFirst && i == 0) continue;
      Constraint c;
      if (g.relation == Relation::kInRegion) {
        const auto r = constraints::RegionNamed(g.region == "{side}" ? region : g.region);
        c = Constraint::InRegion(r.value_or(constraints::Region::kAnywhere),
                                 g.region == "{side}" ? side_frame : frame);
      } else {
        const Object* reference = g.kind == GoalSpec::Kind::kEachButFirst ? objects.front()
                                                                            : references.front();
        if (reference->id == o->id) continue;
        c = Constraint::Relative(g.relation, {reference->id},
                                 constraints::IsDirectional(g.relation) ? frame : Frame::kRobot);
      }
      // What stands on an object the task moves travels with it.
      const scene::Resting resting = scene.RestingOn(*o);
      if (tpl->order == "top_first" && resting.kind != scene::Resting::Kind::kTable) {
        const bool carried = std::any_of(objects.begin(), objects.end(),
                                         [&](const Object* x) { return x->id == resting.id; });
        if (carried) continue;
      }
      out.items.push_back({o->id, {c}, false, {}});
    }
  }
  std::map<std::string, std::string> values = {{"side", SidePhrase(region)}};
  for (const auto& [name, objects] : bound) {
    std::vector<std::string> ids;
    for (const Object* o : objects) ids.push_back(o->id);
    values[name] = ids.empty() ? "nothing" : (named.empty() && name == "items" ? "everything"
                                                                                : scene::JoinList(ids));
  }
  out.summary = Fill(tpl->summary, values);
  return out;
}

TaskGoals StackGoals(std::vector<const Object*> objects) {
  TaskGoals out;
  std::erase(objects, nullptr);
  // Flat tops first, then the larger before the smaller.
  std::stable_sort(objects.begin(), objects.end(), [](const Object* a, const Object* b) {
    if (a->is_support() != b->is_support()) return a->is_support();
    return scene::Area(a->model->footprint) > scene::Area(b->model->footprint);
  });
  if (objects.size() < 2) {
    out.refusal = "a stack needs two objects or more";
    return out;
  }
  std::vector<const Object*> pile = {objects.front()};
  std::vector<std::string> left_out;
  for (std::size_t i = 1; i < objects.size(); ++i) {
    const Object* top = pile.back();
    const Object* o = objects[i];
    if (top->is_support()) {
      out.items.push_back({o->id, {Constraint::Relative(Relation::kOnTopOf, {top->id})}, false, {}});
      pile.push_back(o);
      continue;
    }
    const double opening = top->is_container() ? scene::MinWidth(top->Opening()) : 0.0;
    const double needed = scene::MinWidth(o->model->footprint);
    if (top->is_container() && needed <= opening + 0.001) {
      out.items.push_back({o->id, {Constraint::Relative(Relation::kInside, {top->id})}, false, {}});
      pile.push_back(o);
      continue;
    }
    left_out.push_back(o->id + (top->is_container()
                                    ? " does not fit inside " + top->id + " (its opening is " +
                                          scene::FormatMetres(opening) + " wide, " + o->id +
                                          " needs " + scene::FormatMetres(needed) + ")"
                                    : " cannot go on " + top->id + ": it has no flat top"));
  }
  if (!left_out.empty()) out.refusal = scene::JoinList(left_out);
  if (pile.size() < 2) out.items.clear();
  return out;
}

}  // namespace placewise::language
