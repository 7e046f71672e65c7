// The Python module `placewise`: scenes, placements, plans, checks and suites from Python, over
// the facade <placewise/placewise.h>. Results mirror the CLI's JSON; positions are numpy arrays;
// bad input raises placewise.InputError (a ValueError) with the same message and field; the GIL
// is released while the solver, the planner or a suite runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include <placewise/constraints/constraint.h>
#include <placewise/eval/scenario.h>
#include <placewise/placewise.h>
#include <placewise/render/render.h>
#include <placewise/scene/error.h>
#include <placewise/scene/scene_io.h>

namespace py = pybind11;

namespace placewise::python {
namespace {

// placewise.InputError, set when the module is made.
PyObject* g_input_error = nullptr;

// Sets placewise.InputError(message) with .message and .field as the pending Python error.
void SetInputError(const std::string& message, const std::string& field) {
  py::object error = py::reinterpret_borrow<py::object>(g_input_error)(message);
  error.attr("field") = field;
  error.attr("message") = message;
  PyErr_SetObject(g_input_error, error.ptr());
}

[[noreturn]] void Raise(const std::string& message, const std::string& field) {
  SetInputError(message, field);
  throw py::error_already_set();
}

template <typename Result>
const Result& OrRaise(const Result& r) {
  if (r.status == Status::kInvalidInput) Raise(r.message, r.field);
  return r;
}

py::array_t<double> Array(const Eigen::Vector3d& v) {
  py::array_t<double> out(3);
  auto m = out.mutable_unchecked<1>();
  for (int i = 0; i < 3; ++i) m(i) = v[i];
  return out;
}

py::list Checks(const std::vector<constraints::ConstraintCheck>& checks) {
  py::list out;
  for (const constraints::ConstraintCheck& c : checks) {
    py::dict d;
    d["description"] = c.description;
    d["holds"] = c.holds;
    d["margin"] = c.margin;
    d["gap"] = c.gap ? py::cast(*c.gap) : py::none();
    out.append(d);
  }
  return out;
}

py::object JsonLoads(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}
std::string JsonDumps(const py::handle& value) {
  return py::module_::import("json").attr("dumps")(value).cast<std::string>();
}

// A constraint set from a dict or JSON text: {"object": ..., "constraints": [...]}, or one goal
// term {"object": ..., "relation": ..., ...}.
constraints::ConstraintSet ConstraintsOf(const py::handle& given, const scene::Scene& scene) {
  py::object value = py::reinterpret_borrow<py::object>(given);
  if (py::isinstance<py::str>(value)) value = JsonLoads(value.cast<std::string>());
  if (!py::isinstance<py::dict>(value))
    Raise("expected a dict or JSON text: {\"object\": ..., \"constraints\": [...]}", "constraints");
  py::dict d = py::reinterpret_borrow<py::dict>(value);
  if (!d.contains("constraints") && d.contains("relation")) {
    py::dict one;
    py::dict term;
    for (auto item : d) {
      if (item.first.cast<std::string>() != "object") term[item.first] = item.second;
    }
    one["object"] = d["object"];
    py::list list;
    list.append(term);
    one["constraints"] = list;
    d = one;
  }
  return constraints::ParseConstraintSet(JsonDumps(d), &scene);
}

struct PyPlace {
  PlaceResult r;
};
struct PyPlan {
  PlanResult r;
};

PlanOptions PlanOptionsOf(const std::string& llm, const std::string& arm, int max_steps,
                          const std::string& placer_llm, const std::string& llm_url,
                          double timeout) {
  PlanOptions o;
  o.llm = llm;
  o.arm = arm;
  o.max_steps = max_steps;
  o.placer_llm = placer_llm;
  o.model.base_url = llm_url;
  o.model.timeout_s = timeout;
  return o;
}

}  // namespace

PYBIND11_MODULE(placewise, m) {
  m.doc() =
      "placewise: spoken-style tabletop commands to checked, collision-free placements.\n\n"
      "  scene = placewise.Scene.load('scenes/breakfast.json')\n"
      "  r = placewise.place(scene, '025_mug', 'to the left of the plate')\n"
      "  r.position, r.yaw, r.checks          # numpy array, radians, each constraint's margin\n"
      "  p = placewise.plan(scene, 'make a bowl of fruits')\n"
      "  p.status, p.final_answer, p.steps, p.scene\n"
      "  placewise.holds(p.scene, {'object': '013_apple', 'relation': 'inside', 'reference': '024_bowl'})\n"
      "Bad input raises placewise.InputError (a ValueError) with .message and .field.";

  py::object input_error = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc("placewise.InputError",
                                "Bad input: a malformed scene, an unknown object, a bad option. "
                                ".message says what, .field where (\"objects[2].position\").",
                                PyExc_ValueError, nullptr));
  g_input_error = input_error.ptr();
  m.attr("InputError") = input_error;
  // The library's bad-input errors, wherever they come from, as placewise.InputError.
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const scene::InputError& e) {
      SetInputError(e.what(), e.field());
    }
  });

  py::class_<scene::Scene>(m, "Scene", "A table and the objects on it (docs/scene-format.md).")
      .def_static(
          "load",
          [](const std::string& path) { return OrRaise(LoadScene(path)).scene; },
          py::arg("path"), "Reads a scene file; raises InputError naming the field.")
      .def_static(
          "from_json", [](const std::string& text) { return OrRaise(SceneFromJson(text)).scene; },
          py::arg("text"), "A scene from its JSON text.")
      .def_static(
          "from_dict",
          [](const py::dict& d) { return OrRaise(SceneFromJson(JsonDumps(d))).scene; },
          py::arg("scene"), "A scene from a dict of the scene format.")
      .def("to_json", [](const scene::Scene& s) { return scene::WriteScene(s); },
           "The scene file's JSON text.")
      .def("to_dict", [](const scene::Scene& s) { return JsonLoads(scene::WriteScene(s)); },
           "The scene as a dict of the scene format.")
      .def("save", [](const scene::Scene& s, const std::string& path) {
        scene::WriteSceneFile(s, path);
      }, py::arg("path"), "Writes the scene file.")
      .def_property_readonly("ids", [](const scene::Scene& s) { return s.ids(); },
                             "The objects' ids, in the file's order.")
      .def_property_readonly(
          "table_size", [](const scene::Scene& s) { return std::vector<double>{s.table.size.x(), s.table.size.y()}; },
          "[x, y] in metres.")
      .def_property_readonly(
          "held", [](const scene::Scene& s) -> py::object {
            return s.held ? py::cast(s.held->id) : py::none();
          }, "The id of what the gripper holds, or None.")
      .def(
          "position",
          [](const scene::Scene& s, const std::string& id) {
            const scene::Object* o = s.Find(id);
            if (!o) Raise("'" + id + "' is not on the table", "id");
            return Array(o->position);
          },
          py::arg("id"), "An object's position (table frame, metres) as a numpy array.")
      .def("__repr__", [](const scene::Scene& s) {
        return "<placewise.Scene " + std::to_string(s.objects.size()) + " objects>";
      });

  py::class_<PyPlace>(m, "PlaceResult", "Where an object goes, or why it cannot.")
      .def_property_readonly("status", [](const PyPlace& p) { return StatusName(p.r.status); },
                             "'ok', 'infeasible' (no pose meets it) or 'refused' (not a place on "
                             "the table: 'on the floor').")
      .def_property_readonly("ok", [](const PyPlace& p) { return p.r.ok(); })
      .def_property_readonly("message", [](const PyPlace& p) { return p.r.message; },
                             "Why not, when not placed.")
      .def_property_readonly("object", [](const PyPlace& p) { return p.r.object; })
      .def_property_readonly("position", [](const PyPlace& p) { return Array(p.r.position); },
                             "Table frame, metres (numpy array of 3).")
      .def_property_readonly("yaw", [](const PyPlace& p) { return p.r.yaw; }, "Radians.")
      .def_property_readonly("checks", [](const PyPlace& p) { return Checks(p.r.checks); },
                             "Each constraint: description, holds, margin (m), gap (m).")
      .def_property_readonly("blocking", [](const PyPlace& p) { return p.r.detail.blocking; },
                             "Indices of the constraints responsible when infeasible.")
      .def_property_readonly("scene", [](const PyPlace& p) -> py::object {
        return p.r.ok() ? py::cast(p.r.scene) : py::none();
      }, "The scene with the object placed (None when not placed).")
      .def_property_readonly("solve_ms", [](const PyPlace& p) { return p.r.detail.solve_ms; })
      .def("__bool__", [](const PyPlace& p) { return p.r.ok(); })
      .def("__repr__", [](const PyPlace& p) {
        return "<placewise.PlaceResult " + std::string(StatusName(p.r.status)) + " " + p.r.object + ">";
      });

  py::class_<PyPlan>(m, "PlanResult", "What the planner did, and the scene it left.")
      .def_property_readonly("status", [](const PyPlan& p) { return StatusName(p.r.status); },
                             "'ok', 'refused', 'needs_clarification', 'step_limit', "
                             "'model_failed', 'not_done' (claimed, not seen in the scene), "
                             "'deadline' or 'interrupted'.")
      .def_property_readonly("ok", [](const PyPlan& p) { return p.r.ok(); })
      .def_property_readonly("final_answer", [](const PyPlan& p) { return p.r.outcome.final_answer; })
      .def_property_readonly("message", [](const PyPlan& p) { return p.r.message; })
      .def_property_readonly("reason", [](const PyPlan& p) { return p.r.outcome.reason; },
                             "A refusal's code: missing_object, off_table, not_movable, ...")
      .def_property_readonly("question", [](const PyPlan& p) { return p.r.outcome.question; })
      .def_property_readonly("candidates", [](const PyPlan& p) { return p.r.outcome.candidates; })
      .def_property_readonly("scene", [](const PyPlan& p) { return p.r.outcome.scene; },
                             "The final scene.")
      .def_property_readonly(
          "steps",
          [](const PyPlan& p) {
            py::list out;
            for (const agent::Step& s : p.r.outcome.steps) {
              py::dict d;
              d["thought"] = s.thought;
              d["action"] = s.action;
              d["action_input"] = s.action_input;
              d["observation"] = s.observation;
              d["ok"] = s.ok;
              out.append(d);
            }
            return out;
          },
          "Each step: thought, action, action_input, observation, ok.")
      .def("__bool__", [](const PyPlan& p) { return p.r.ok(); })
      .def("__repr__", [](const PyPlan& p) {
        return "<placewise.PlanResult " + std::string(StatusName(p.r.status)) + ">";
      });

  m.def(
      "place",
      [](const scene::Scene& scene, const std::string& object, py::object where,
         py::object constraints) {
        if (where.is_none() == constraints.is_none())
          Raise("give where= (words) or constraints= (a dict), not both or neither", "where");
        PyPlace out;
        if (!where.is_none()) {
          const std::string words = where.cast<std::string>();
          py::gil_scoped_release release;
          out.r = Place(scene, object, words);
        } else {
          py::dict given;
          if (py::isinstance<py::list>(constraints)) {
            given["object"] = object;
            given["constraints"] = constraints;
          } else {
            given = py::reinterpret_borrow<py::dict>(
                py::isinstance<py::str>(constraints) ? JsonLoads(constraints.cast<std::string>())
                                                     : constraints);
            if (!given.contains("object")) given["object"] = object;
          }
          const constraints::ConstraintSet set = ConstraintsOf(given, scene);
          py::gil_scoped_release release;
          out.r = Place(scene, set);
        }
        OrRaise(out.r);
        return out;
      },
      py::arg("scene"), py::arg("object"), py::arg("where") = py::none(),
      py::arg("constraints") = py::none(),
      "Where `object` goes: where='to the left of the plate', or constraints=[{'relation': "
      "'left_of', 'reference': '029_plate'}] (docs/constraints.md). Infeasible is a status, bad "
      "input an InputError.");

  m.def(
      "plan",
      [](const scene::Scene& scene, py::object command, const std::string& llm,
         const std::string& arm, int max_steps, const std::string& placer_llm,
         const std::string& llm_url, double timeout) -> py::object {
        const PlanOptions options = PlanOptionsOf(llm, arm, max_steps, placer_llm, llm_url, timeout);
        if (py::isinstance<py::str>(command)) {
          const std::string text = command.cast<std::string>();
          PyPlan out;
          {
            py::gil_scoped_release release;
            out.r = Plan(scene, text, options);
          }
          OrRaise(out.r);
          return py::cast(out);
        }
        const std::vector<std::string> commands = command.cast<std::vector<std::string>>();
        std::vector<PlanResult> results;
        {
          py::gil_scoped_release release;
          results = PlanSession(scene, commands, options);
        }
        py::list out;
        for (const PlanResult& r : results) {
          OrRaise(r);
          out.append(PyPlan{r});
        }
        return out;
      },
      py::arg("scene"), py::arg("command"), py::arg("llm") = "offline", py::arg("arm") = "none",
      py::arg("max_steps") = 0, py::arg("placer_llm") = "", py::arg("llm_url") = "",
      py::arg("timeout") = 120.0,
      "Carries out a command with the ReAct agent (llm='offline' needs no server; "
      "'ollama:MODEL', 'openai:MODEL'); a list of commands is a session, a result each. "
      "arm='none' moves objects without a robot; 'panda' plans every motion for the mobile robot "
      "beside the table (it drives to where it reaches); 'fixed' for the Panda on the table top.");

  m.def(
      "holds",
      [](const scene::Scene& scene, py::object constraint, py::object where) {
        HoldsResult r;
        if (!where.is_none()) {
          r = Holds(scene, constraint.cast<std::string>(), where.cast<std::string>());
        } else {
          r = Holds(scene, ConstraintsOf(constraint, scene));
        }
        OrRaise(r);
        return r.holds;
      },
      py::arg("scene"), py::arg("constraint"), py::arg("where") = py::none(),
      "Whether a constraint holds in the scene as it is: a goal term {'object': '013_apple', "
      "'relation': 'inside', 'reference': '024_bowl'}, a constraint set {'object': ..., "
      "'constraints': [...]}, or holds(scene, '013_apple', 'in the bowl').");

  m.def(
      "check",
      [](const scene::Scene& final_scene, const py::list& goals, py::object start) {
        // The goal terms of docs/suites.md, judged as a suite would: what no term names must
        // stay within 1 cm of where it stood in `start` (the final scene when not given).
        const scene::Scene& before =
            start.is_none() ? final_scene : start.cast<const scene::Scene&>();
        py::dict scenario;
        scenario["id"] = "check";
        scenario["category"] = "high_level";
        scenario["command"] = "check";
        scenario["scene"] = JsonLoads(scene::WriteScene(before));
        scenario["goal"] = goals;
        py::dict suite;
        suite["version"] = 1;
        suite["suite"] = "check";
        py::list list;
        list.append(scenario);
        suite["scenarios"] = list;
        const eval::Suite parsed = eval::ParseSuite(JsonDumps(suite), "goals");
        eval::PlanEnding ending;
        const eval::GoalCheck c = eval::CheckGoal(parsed.scenarios.front(), final_scene, ending);
        py::dict out;
        out["met"] = c.met;
        out["failures"] = c.failures;
        return out;
      },
      py::arg("scene"), py::arg("goals"), py::arg("start") = py::none(),
      "Judges a final scene by goal terms (docs/suites.md), for scoring one's own simulator's "
      "output: {'met': bool, 'failures': [...]}. With start=, objects no term names must not "
      "have moved.");

  m.def(
      "evaluate",
      [](const std::string& suite, const std::string& llm, const std::string& arm, int repeat,
         int jobs, const std::string& out_dir) {
        EvaluateOptions options;
        options.plan = PlanOptionsOf(llm, arm, 0, "", "", 120.0);
        options.repeat = repeat;
        options.jobs = jobs;
        options.out_dir = out_dir;
        EvaluateResult r;
        {
          py::gil_scoped_release release;
          r = Evaluate(suite, options);
        }
        OrRaise(r);
        py::dict out;
        py::list categories;
        for (const eval::CategoryRow& c : r.summary.categories) {
          py::dict row;
          row["category"] = c.category;
          row["runs"] = c.runs;
          row["successes"] = c.successes;
          row["success_rate"] = c.success_rate;
          row["mean_steps"] = c.mean_steps;
          categories.append(row);
        }
        out["suite"] = r.summary.suite;
        out["categories"] = categories;
        py::list records;
        for (const eval::RunRecord& rec : r.records) {
          py::dict d;
          d["id"] = rec.id;
          d["category"] = rec.category;
          d["success"] = rec.success;
          d["failure"] = rec.failure;
          records.append(d);
        }
        out["records"] = records;
        return out;
      },
      py::arg("suite"), py::arg("llm") = "offline", py::arg("arm") = "none", py::arg("repeat") = 1,
      py::arg("jobs") = 1, py::arg("out_dir") = "",
      "Runs a suite file (docs/suites.md): {'suite', 'categories': [{category, runs, successes, "
      "success_rate, mean_steps}], 'records': [{id, category, success, failure}]}.");

  m.def(
      "render",
      [](const scene::Scene& scene, const std::string& path, const std::string& title) {
        render::RenderOptions options;
        options.title = title;
        render::WritePng(render::RenderScene(scene, std::nullopt, options), path);
      },
      py::arg("scene"), py::arg("path"), py::arg("title") = "",
      "Draws the scene top-down to a PNG file.");
}

}  // namespace placewise::python
