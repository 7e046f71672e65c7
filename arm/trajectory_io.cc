#include <placewise/arm/trajectory_io.h>

#include <nlohmann/json.hpp>

#include <placewise/scene/error.h>

namespace placewise::arm {

using nlohmann::json;
using nlohmann::ordered_json;

std::string TrajectoryJson(const RobotModel& robot, const std::vector<Motion>& motions) {
  ordered_json out;
  out["robot"] = robot.name();
  ordered_json names = ordered_json::array();
  for (const JointInfo& j : robot.joints()) names.push_back(j.name);
  out["joint_names"] = names;
  if (!robot.mount_joints().empty()) {
    ordered_json mount_names = ordered_json::array();
    for (const JointInfo& j : robot.mount_joints()) mount_names.push_back(j.name);
    out["mount_joint_names"] = mount_names;
  }
  out["max_opening"] = robot.max_opening();
  double start = 0.0;
  ordered_json list = ordered_json::array();
  for (const Motion& m : motions) {
    ordered_json motion;
    motion["label"] = m.label;
    motion["kind"] = m.kind;
    motion["start"] = start;
    motion["times"] = m.trajectory.times;
    ordered_json positions = ordered_json::array();
    for (const Eigen::VectorXd& q : m.trajectory.positions) {
      positions.push_back(std::vector<double>(q.data(), q.data() + q.size()));
    }
    motion["positions"] = positions;
    if (!m.mount.empty()) {
      ordered_json mount = ordered_json::array();
      for (const Eigen::VectorXd& v : m.mount) {
        mount.push_back(std::vector<double>(v.data(), v.data() + v.size()));
      }
      motion["mount"] = mount;
    }
    if (!m.opening.empty()) motion["opening"] = m.opening;
    list.push_back(motion);
    start += m.trajectory.duration();
  }
  out["duration"] = start;
  out["motions"] = list;
  return out.dump(1);
}

std::vector<Motion> ParseTrajectoryJson(const std::string& text, const RobotModel& robot,
                                        const std::string& source) {
  const json doc = json::parse(text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) {
    throw scene::InputError(source, "not a JSON object");
  }
  const auto field = [&](const std::string& name) { return source + "." + name; };
  if (!doc.contains("joint_names") || !doc["joint_names"].is_array()) {
    throw scene::InputError(field("joint_names"), "missing: the joints the positions are for");
  }
  std::vector<std::string> names;
  for (const JointInfo& j : robot.joints()) names.push_back(j.name);
  if (doc["joint_names"].get<std::vector<std::string>>() != names) {
    throw scene::InputError(field("joint_names"), "do not match the joints of " + robot.name());
  }
  if (!doc.contains("motions") || !doc["motions"].is_array()) {
    throw scene::InputError(field("motions"), "missing: a list of motions");
  }
  std::vector<Motion> out;
  for (std::size_t i = 0; i < doc["motions"].size(); ++i) {
    const json& m = doc["motions"][i];
    const std::string at = field("motions[" + std::to_string(i) + "]");
    if (!m.is_object() || !m.contains("times") || !m.contains("positions") ||
        !m["times"].is_array() || !m["positions"].is_array() ||
        m["times"].size() != m["positions"].size()) {
      throw scene::InputError(at, "needs \"times\" and \"positions\" of the same length");
    }
    Motion motion;
    motion.label = m.value("label", "");
    motion.kind = m.value("kind", "arm");
    const std::size_t samples = m["times"].size();
    const std::size_t mounts = robot.mount_joints().size();
    if (m.contains("mount")) {
      if (!m["mount"].is_array() || m["mount"].size() != samples) {
        throw scene::InputError(at + ".mount", "needs one mount per time");
      }
      for (std::size_t k = 0; k < samples; ++k) {
        const json& v = m["mount"][k];
        if (!v.is_array() || v.size() != mounts) {
          throw scene::InputError(at + ".mount[" + std::to_string(k) + "]",
                                  "needs " + std::to_string(mounts) + " mount joint values");
        }
        Eigen::VectorXd value(static_cast<Eigen::Index>(mounts));
        for (std::size_t j = 0; j < mounts; ++j) {
          if (!v[j].is_number()) {
            throw scene::InputError(at + ".mount[" + std::to_string(k) + "]", "not a number");
          }
          value[static_cast<Eigen::Index>(j)] = v[j].get<double>();
        }
        motion.mount.push_back(value);
      }
    }
    if (m.contains("opening")) {
      if (!m["opening"].is_array() || m["opening"].size() != samples) {
        throw scene::InputError(at + ".opening", "needs one opening per time");
      }
      for (const json& o : m["opening"]) {
        if (!o.is_number()) throw scene::InputError(at + ".opening", "not a number");
        motion.opening.push_back(o.get<double>());
      }
    }
    for (std::size_t k = 0; k < m["times"].size(); ++k) {
      const json& q = m["positions"][k];
      if (!m["times"][k].is_number() || !q.is_array() ||
          q.size() != static_cast<std::size_t>(robot.dof())) {
        throw scene::InputError(at + ".positions[" + std::to_string(k) + "]",
                                "needs " + std::to_string(robot.dof()) + " joint values");
      }
      Eigen::VectorXd v(robot.dof());
      for (int j = 0; j < robot.dof(); ++j) {
        if (!q[j].is_number()) {
          throw scene::InputError(at + ".positions[" + std::to_string(k) + "]", "not a number");
        }
        v[j] = q[j].get<double>();
      }
      motion.trajectory.times.push_back(m["times"][k].get<double>());
      motion.trajectory.positions.push_back(v);
    }
    out.push_back(std::move(motion));
  }
  return out;
}

std::vector<Eigen::Vector3d> ToolPath(const RobotModel& robot, const std::vector<Motion>& motions) {
  std::vector<Eigen::Vector3d> out;
  RobotModel moved = robot;
  const Eigen::Isometry3d root = robot.root_pose();
  for (const Motion& m : motions) {
    for (std::size_t k = 0; k < m.trajectory.positions.size(); ++k) {
      if (k < m.mount.size()) moved.set_mount(m.mount[k], root);
      out.push_back(moved.ToolPose(m.trajectory.positions[k]).translation());
    }
  }
  return out;
}

}  // namespace placewise::arm
