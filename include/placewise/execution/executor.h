// Executors carry out what the planner decides: take an object into the hand, put the held
// object down at a pose. Two ship: ImmediateExecutor here (the object simply moves) and
// arm::MotionExecutor (every motion planned and checked, so it may refuse: "out of reach").
// The agent's tools call this interface only, so the agent links no motion planning.
//
//   ImmediateExecutor executor;
//   Outcome r = executor.Pick(scene, "011_banana");     // scene.held is the banana
//   r = executor.Place(scene, {0.1, 0.2, 0.0}, 0.0);    // back on the table
//   if (!r.ok()) r.reason;                              // for the planner's Observation
#pragma once

#include <Eigen/Core>
#include <string>

#include <placewise/scene/scene.h>

namespace placewise::execution {

struct [[nodiscard]] Outcome {
  enum class Status {
    kDone,
    kUnreachable,  // no stand, grasp or arm configuration reaches it
    kNoPath,       // reachable, but no collision-free motion was found in time
    kFailed,       // anything else: nothing held, the object slipped, ...
  };
  Status status = Status::kDone;
  std::string reason;        // for the planner: "011_banana is out of reach"
  double planning_ms = 0.0;  // motion planning time of this pick or place (0 without a robot)

  bool ok() const { return status == Status::kDone; }
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Moves object `id` (on the table or a support, nothing on it: checked by the caller) into
  // the hand.
  virtual Outcome Pick(scene::Scene& scene, const std::string& id) = 0;
  // Puts the held object down with its origin at `position` and the given yaw.
  virtual Outcome Place(scene::Scene& scene, const Eigen::Vector3d& position, double yaw) = 0;
  // Whether Place could work there (the robot reaches it); the solver offers poses best first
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
  Outcome Pick(scene::Scene& scene, const std::string& id) override;
  Outcome Place(scene::Scene& scene, const Eigen::Vector3d& position, double yaw) override;
  std::string name() const override { return "immediate"; }
};

}  // namespace placewise::execution
