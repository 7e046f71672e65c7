// The placing reasoner: the held object and a phrase ("to the left of the plate") in, symbolic
// constraints out (never coordinates). Offline: the phrase grammar. With a model: a few-shot
// prompt and a JSON schema; the answer is parsed, validated against the scene (ids, relation
// names, fields) and, if invalid, sent back once with the error for repair.
//
//   PhraseReasoner offline;
//   ReasonerResult r = offline.Reason(scene, "011_banana", "on the plate");
//   if (r.constraints) solver.Solve(scene, *r.constraints);
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <placewise/agent/language_model.h>
#include <placewise/constraints/constraint.h>
#include <placewise/scene/scene.h>

namespace placewise::agent {

// One call to a model, for the transcript.
struct ModelCall {
  std::string purpose;  // "placer", "placer repair"
  std::string reply;
  double latency_ms = 0.0;
  int prompt_tokens = 0;
  int completion_tokens = 0;
};

struct [[nodiscard]] ReasonerResult {
  std::optional<constraints::ConstraintSet> constraints;
  std::string error;  // why there are none: the phrase, a reference, the model's answer
  std::vector<ModelCall> calls;
};

class PlacementReasoner {
 public:
  virtual ~PlacementReasoner() = default;
  // `object` is the held object's id; `where` the phrase the planner wrote.
  virtual ReasonerResult Reason(const scene::Scene& scene, const std::string& object,
                                const std::string& where) = 0;
  virtual std::string name() const = 0;
};

// Offline: language::ParsePlacementPhrase.
class PhraseReasoner : public PlacementReasoner {
 public:
  ReasonerResult Reason(const scene::Scene& scene, const std::string& object,
                        const std::string& where) override;
  std::string name() const override { return "phrase grammar"; }
};

// With a model: prompts/placer.txt (few-shot) and prompts/constraints.schema.json.
class ModelReasoner : public PlacementReasoner {
 public:
  // `prompt` and `schema` are the texts of placer.txt and constraints.schema.json.
  ModelReasoner(LanguageModel& model, std::string prompt, std::string schema);
  ReasonerResult Reason(const scene::Scene& scene, const std::string& object,
                        const std::string& where) override;
  std::string name() const override { return "model " + model_.name(); }

 private:
  LanguageModel& model_;
  std::string prompt_;
  std::string schema_;
};

// The scene as the placer prompt lists it: one line per object with id, class, name,
// categories, colour, size and position, then the held object.
std::string DescribeSceneForModel(const scene::Scene& scene);

// The constraint set a model wrote: the JSON object in `text` (markdown fences and prose around
// it are dropped), parsed and validated against the scene and the held object. Throws
// scene::InputError naming what is wrong.
constraints::ConstraintSet ParseModelConstraints(const std::string& text, const scene::Scene& scene,
                                                 const std::string& object);

}  // namespace placewise::agent
