// Executors carry out what the tools decide: take an object into the hand, put the held object
// down at a pose. This issue ships the immediate executor (the object simply moves); the arm
// issue adds one that plans and checks every motion and may refuse ("out of reach").
//
//   ImmediateExecutor executor;
//   ExecutionResult r = executor.Pick(scene, "011_banana");   // scene.held is the banana
//   r = executor.Place(scene, {0.1, 0.2, 0.0}, 0.0);          // back on the table
#pragma once

#include <Eigen/Core>
#include <string>

#include <placewise/scene/scene.h>

namespace placewise::agent {

struct [[nodiscard]] ExecutionResult {
  enum class Status { kDone, kUnreachable, kFailed };
  Status status = Status::kDone;
  std::string reason;  // for the planner: "011_banana is out of reach"

  bool ok() const { return status == Status::kDone; }
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Moves object `id` (on the table, nothing on it, checked by the caller) into the hand.
  virtual ExecutionResult Pick(scene::Scene& scene, const std::string& id) = 0;
  // Puts the held object down with its origin at `position` and the given yaw.
  virtual ExecutionResult Place(scene::Scene& scene, const Eigen::Vector3d& position,
                                double yaw) = 0;
  // Whether Place could work there (the arm reaches it); the solver offers poses best first
  // until one passes. The immediate executor reaches everywhere.
  virtual bool CanPlace(const scene::Scene& scene, const Eigen::Vector3d& position,
                        double yaw) const {
    (void)scene;
    (void)position;
    (void)yaw;
    return true;
  }
  virtual std::string name() const = 0;
};

// Moves objects without a robot: the held object lands exactly where the solver put it.
class ImmediateExecutor : public Executor {
 public:
  ExecutionResult Pick(scene::Scene& scene, const std::string& id) override;
  ExecutionResult Place(scene::Scene& scene, const Eigen::Vector3d& position, double yaw) override;
  std::string name() const override { return "immediate"; }
};

}  // namespace placewise::agent
