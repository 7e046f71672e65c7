#include <placewise/agent/arm_executor.h>

namespace placewise::agent {
namespace {

ExecutionResult Convert(const arm::MotionOutcome& outcome) {
  switch (outcome.status) {
    case arm::MotionOutcome::Status::kDone:
      return {};
    case arm::MotionOutcome::Status::kUnreachable:
      return {ExecutionResult::Status::kUnreachable, outcome.reason};
    default:
      return {ExecutionResult::Status::kFailed, outcome.reason};
  }
}

}  // namespace

ExecutionResult ArmExecutor::Pick(scene::Scene& scene, const std::string& id) {
  return Convert(arm_.Pick(scene, id));
}

ExecutionResult ArmExecutor::Place(scene::Scene& scene, const Eigen::Vector3d& position,
                                   double yaw) {
  return Convert(arm_.Place(scene, position, yaw));
}

bool ArmExecutor::CanPlace(const scene::Scene& scene, const Eigen::Vector3d& position,
                           double yaw) const {
  return arm_.CanPlace(scene, position, yaw);
}

}  // namespace placewise::agent
