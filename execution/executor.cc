#include <placewise/execution/executor.h>

#include <algorithm>

namespace placewise::execution {

Outcome ImmediateExecutor::Pick(scene::Scene& scene, const std::string& id) {
  const auto it = std::find_if(scene.objects.begin(), scene.objects.end(),
                               [&](const scene::Object& o) { return o.id == id; });
  if (it == scene.objects.end())
    return {Outcome::Status::kFailed, id + " is not on the table"};
  if (scene.held)
    return {Outcome::Status::kFailed, "the hand already holds " + scene.held->id};
  scene.held = *it;
  scene.objects.erase(it);
  return {};
}

Outcome ImmediateExecutor::Place(scene::Scene& scene, const Eigen::Vector3d& position,
                                         double yaw) {
  if (!scene.held) return {Outcome::Status::kFailed, "the hand is empty"};
  scene::Object object = *scene.held;
  object.position = position;
  object.yaw = yaw;
  scene.objects.push_back(std::move(object));
  scene.held.reset();
  return {};
}

}  // namespace placewise::execution
