// The agent's executor on the arm (arm/): every pick and place planned and checked with OMPL
// and FCL, the outcome an Observation naming the reason ("011_banana is out of reach").
//
//   arm::MotionExecutor arm(arm::RobotModel::Panda(), {});
//   ArmExecutor executor(arm);
//   World world(scene, executor, reasoner);
#pragma once

#include <string>

#include <placewise/agent/executor.h>
#include <placewise/arm/executor.h>

namespace placewise::agent {

class ArmExecutor : public Executor {
 public:
  explicit ArmExecutor(arm::MotionExecutor& arm) : arm_(arm) {}

  ExecutionResult Pick(scene::Scene& scene, const std::string& id) override;
  ExecutionResult Place(scene::Scene& scene, const Eigen::Vector3d& position, double yaw) override;
  bool CanPlace(const scene::Scene& scene, const Eigen::Vector3d& position,
                double yaw) const override;
  std::string name() const override { return "arm " + arm_.robot().name(); }

  arm::MotionExecutor& arm() { return arm_; }

 private:
  arm::MotionExecutor& arm_;
};

}  // namespace placewise::agent
