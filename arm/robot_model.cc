#include <placewise/arm/robot_model.h>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include <placewise/scene/error.h>
#include <placewise/scene/shape.h>

namespace placewise::arm {

extern const std::string_view kPandaUrdf;
extern const std::string_view kMobilePandaUrdf;

namespace {

// Where the tree pass of LinkPoses takes a link's motion from.
enum class Motion {
  kFixed,
  kChainRevolute,
  kChainPrismatic,
  kFinger,
  kMountRevolute,   // above base_link: a mobile base's yaw, ...
  kMountPrismatic,  // ... its x and y, a torso lift
  kUnsupported,
};

// One link of the URDF tree, parents before children.
struct TreeLink {
  std::string name;
  int parent = -1;    // index into the tree; -1: the root
  std::string joint;  // the parent joint's name; empty for the root
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link -> joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  Motion motion = Motion::kFixed;
  int index = -1;      // kChain*: index into q; kFinger: into the fingers; kMount*: the mount
  int collision = -1;  // index into links(), -1 without collision geometry
};

struct Finger {
  std::string joint;
  double upper = 0.0;
  double share = 0.0;  // the fraction of the total opening this finger moves
};

}  // namespace

struct RobotModel::Impl {
  std::string name;
  KDL::Chain chain;
  std::vector<JointInfo> joints;
  std::vector<LinkInfo> links;
  std::vector<std::pair<int, int>> allowed;
  std::vector<TreeLink> tree;
  std::vector<Finger> fingers;
  // The root of the URDF tree in the base link's frame (identity unless base_link is not the
  // root), for the current mount; the mount joints between them and their values.
  Eigen::Isometry3d root_in_base = Eigen::Isometry3d::Identity();
  std::vector<JointInfo> mount_joints;
  Eigen::VectorXd mount;
  int base_index = 0;  // base_link's index in the tree
  Eigen::VectorXd home;
  double max_opening = 0.0;
  double finger_length = 0.0;
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();

  void CheckSize(const Eigen::VectorXd& q, const char* what) const {
    if (q.size() != static_cast<Eigen::Index>(joints.size())) {
      throw std::invalid_argument(std::string("RobotModel::") + what + ": q has " +
                                  std::to_string(q.size()) + " entries, the robot has " +
                                  std::to_string(joints.size()) + " joints");
    }
  }

  // Every tree link's pose in the table frame.
  std::vector<Eigen::Isometry3d> TreePoses(const Eigen::VectorXd& q, double opening) const {
    const double clamped = std::clamp(opening, 0.0, max_opening);
    const Eigen::Isometry3d root = base_pose * root_in_base;
    return TreePosesFrom(root, q, clamped);
  }

  std::vector<Eigen::Isometry3d> TreePosesFrom(const Eigen::Isometry3d& root,
                                               const Eigen::VectorXd& q, double clamped) const {
    std::vector<Eigen::Isometry3d> poses(tree.size());
    for (size_t i = 0; i < tree.size(); ++i) {
      const TreeLink& link = tree[i];
      Eigen::Isometry3d pose = (link.parent < 0 ? root : poses[link.parent]) * link.origin;
      switch (link.motion) {
        case Motion::kChainRevolute:
          pose.rotate(Eigen::AngleAxisd(q[link.index], link.axis));
          break;
        case Motion::kChainPrismatic:
          pose.translate(link.axis * q[link.index]);
          break;
        case Motion::kFinger:
          pose.translate(link.axis * (clamped * fingers[link.index].share));
          break;
        case Motion::kMountRevolute:
          pose.rotate(Eigen::AngleAxisd(mount[link.index], link.axis));
          break;
        case Motion::kMountPrismatic:
          pose.translate(link.axis * mount[link.index]);
          break;
        case Motion::kFixed:
        case Motion::kUnsupported:  // only links without collision geometry: never reported
          break;
      }
      poses[i] = pose;
    }
    return poses;
  }

  // base_link in the root's frame at the current mount.
  Eigen::Isometry3d BaseInRoot() const {
    const std::vector<Eigen::Isometry3d> poses =
        TreePosesFrom(Eigen::Isometry3d::Identity(), home, 0.0);
    return poses[base_index];
  }
};

namespace {

using scene::InputError;

[[noreturn]] void Fail(const std::string& source, const std::string& message) {
  throw InputError("robot", source + ": " + message);
}

Eigen::Isometry3d ToEigen(const urdf::Pose& pose) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  Eigen::Quaterniond r(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  out.linear() = r.normalized().toRotationMatrix();
  return out;
}

KDL::Frame ToKdl(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

Eigen::Isometry3d ToEigen(const KDL::Frame& frame) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    out.translation()[r] = frame.p[r];
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = frame.M(r, c);
  }
  return out;
}

// urdfdom reports its parse errors through console_bridge, not through its return value. This
// collects them so the InputError can say what was wrong instead of "the URDF did not parse".
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

// urdfdom passes TinyXML's error description on unchanged, without saying it is one.
bool IsXmlError(const std::string& text) {
  static const std::set<std::string> kTinyXmlErrors = {
      "Error",
      "Failed to open file",
      "Error parsing Element.",
      "Failed to read Element name",
      "Error reading Element value.",
      "Error reading Attributes.",
      "Error: empty tag.",
      "Error reading end tag.",
      "Error parsing Unknown.",
      "Error parsing Comment.",
      "Error parsing Declaration.",
      "Error document empty.",
      "Error null (0) or unexpected EOF found in input stream.",
      "Error parsing CDATA.",
      "Error when TiXmlDocument added to document, because TiXmlDocument can only be at the root.",
  };
  return kTinyXmlErrors.contains(text);
}

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& xml, const std::string& source) {
  // console_bridge's output handler is process-wide.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CollectingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    handler.errors.emplace_back(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  if (model) return model;
  std::string message = "not a valid URDF";
  if (handler.errors.size() == 1 && IsXmlError(handler.errors.front())) {
    message = "not well-formed XML (" + handler.errors.front() + ")";
  } else if (!handler.errors.empty()) {
    message += ": ";
    // The first error is the cause; urdfdom's later ones only say which element it gave up on.
    for (size_t i = 0; i < handler.errors.size() && i < 3; ++i) {
      if (i > 0) message += "; ";
      message += handler.errors[i];
    }
  }
  Fail(source, message);
}

const char* JointTypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

bool Movable(const urdf::Joint& joint) { return joint.type != urdf::Joint::FIXED; }

std::vector<urdf::CollisionSharedPtr> CollisionsOf(const urdf::Link& link) {
  if (!link.collision_array.empty()) return link.collision_array;
  if (link.collision) return {link.collision};
  return {};
}

std::vector<Primitive> PrimitivesOf(const urdf::Link& link, const std::string& source) {
  std::vector<Primitive> out;
  const std::string where = "link " + link.name;
  for (const urdf::CollisionSharedPtr& collision : CollisionsOf(link)) {
    if (!collision || !collision->geometry) Fail(source, where + ": <collision> without geometry");
    const Eigen::Isometry3d origin = ToEigen(collision->origin);
    const urdf::Geometry& geometry = *collision->geometry;
    const std::string what =
        where + (collision->name.empty() ? "" : ", collision '" + collision->name + "'");
    switch (geometry.type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(geometry);
        const Eigen::Vector3d size(box.dim.x, box.dim.y, box.dim.z);
        if (!(size.minCoeff() > 0.0)) Fail(source, what + ": box sizes must be positive");
        out.push_back(Primitive::Box(size, origin));
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
        if (!(cylinder.radius > 0.0) || !(cylinder.length > 0.0)) {
          Fail(source, what + ": cylinder radius and length must be positive");
        }
        // URDF has no capsule element; the naming convention of robot_model.h marks them.
        const bool capsule = collision->name.rfind("capsule", 0) == 0;
        out.push_back(capsule ? Primitive::Capsule(cylinder.radius, cylinder.length, origin)
                              : Primitive::Cylinder(cylinder.radius, cylinder.length, origin));
        break;
      }
      case urdf::Geometry::SPHERE: {
        const auto& sphere = static_cast<const urdf::Sphere&>(geometry);
        if (!(sphere.radius > 0.0)) Fail(source, what + ": sphere radius must be positive");
        out.push_back(Primitive::Sphere(sphere.radius, origin));
        break;
      }
      case urdf::Geometry::MESH:
        Fail(source, where + ": mesh collisions are not supported, use box/cylinder/sphere");
    }
  }
  return out;
}

JointInfo ChainJointInfo(const urdf::Joint& joint, double acceleration_scale,
                         const std::string& source) {
  const std::string where = "joint " + joint.name;
  JointInfo info;
  info.name = joint.name;
  info.prismatic = joint.type == urdf::Joint::PRISMATIC;
  if (!joint.limits) Fail(source, where + ": no <limit> element (velocity and position limits)");
  if (joint.type == urdf::Joint::CONTINUOUS) {
    // Planning needs bounds; one turn either way covers every orientation.
    info.lower = -std::numbers::pi;
    info.upper = std::numbers::pi;
  } else {
    info.lower = joint.limits->lower;
    info.upper = joint.limits->upper;
    if (!(info.lower < info.upper)) {
      std::ostringstream out;
      out << where << ": <limit> lower (" << info.lower << ") must be below upper (" << info.upper
          << ")";
      Fail(source, out.str());
    }
  }
  info.max_velocity = joint.limits->velocity;
  if (!(info.max_velocity > 0.0) || !std::isfinite(info.max_velocity)) {
    Fail(source, where + ": <limit> velocity must be positive");
  }
  info.max_acceleration = acceleration_scale * info.max_velocity;
  return info;
}

// The Panda's "ready" pose, for any URDF whose chain is panda_joint1..7.
std::optional<Eigen::VectorXd> PandaReadyPose(const std::vector<JointInfo>& joints) {
  if (joints.size() != 7) return std::nullopt;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name != "panda_joint" + std::to_string(i + 1)) return std::nullopt;
  }
  Eigen::VectorXd q(7);
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

// A capsule (segment a-b, radius) that encloses a primitive in the table frame.
struct BoundingCapsule {
  Eigen::Vector3d a;
  Eigen::Vector3d b;
  double radius = 0.0;
};

BoundingCapsule Enclose(const Primitive& p, const Eigen::Isometry3d& link_pose) {
  const Eigen::Isometry3d pose = link_pose * p.origin;
  switch (p.kind) {
    case Primitive::Kind::kSphere:
      return {pose.translation(), pose.translation(), p.size.x()};
    case Primitive::Kind::kCylinder:  // a capsule of the same radius and axis contains it
    case Primitive::Kind::kCapsule: {
      const Eigen::Vector3d half(0.0, 0.0, 0.5 * p.size.y());
      return {pose * half, pose * (-half), p.size.x()};
    }
    case Primitive::Kind::kBox: {
      // Along the longest edge, as thick as the diagonal of the cross-section.
      int axis = 0;
      p.size.maxCoeff(&axis);
      Eigen::Vector3d half = Eigen::Vector3d::Zero();
      half[axis] = 0.5 * p.size[axis];
      Eigen::Vector3d cross = 0.5 * p.size;
      cross[axis] = 0.0;
      return {pose * half, pose * (-half), cross.norm()};
    }
    case Primitive::Kind::kConvex: {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& point : p.points) centre += point;
      if (!p.points.empty()) centre /= static_cast<double>(p.points.size());
      double radius = 0.0;
      for (const Eigen::Vector3d& point : p.points) {
        radius = std::max(radius, (point - centre).norm());
      }
      return {pose * centre, pose * centre, radius};
    }
  }
  return {};
}

// Least distance between segments p0-p1 and q0-q1 (Ericson, Real-Time Collision Detection 5.1.9).
double SegmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0;
  const Eigen::Vector3d d2 = q1 - q0;
  const Eigen::Vector3d r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double kEpsilon = 1e-12;
  double s = 0.0;
  double t = 0.0;
  if (a <= kEpsilon && e <= kEpsilon) return r.norm();
  if (a <= kEpsilon) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEpsilon) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denominator = a * e - b * b;
      s = denominator > kEpsilon ? std::clamp((b * f - c * e) / denominator, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + d1 * s) - (q0 + d2 * t)).norm();
}

// Whether two links may overlap: bounding capsules closer than `margin`. Never misses a real
// overlap (every primitive lies inside its capsule), may report near misses as overlaps.
bool MayOverlap(const LinkInfo& a, const Eigen::Isometry3d& pose_a, const LinkInfo& b,
                const Eigen::Isometry3d& pose_b, double margin) {
  for (const Primitive& pa : a.collisions) {
    const BoundingCapsule ca = Enclose(pa, pose_a);
    for (const Primitive& pb : b.collisions) {
      const BoundingCapsule cb = Enclose(pb, pose_b);
      if (SegmentDistance(ca.a, ca.b, cb.a, cb.b) < ca.radius + cb.radius + margin) return true;
    }
  }
  return false;
}

std::unique_ptr<RobotModel::Impl> Build(const urdf::ModelInterface& model,
                                        const RobotOptions& options, const std::string& source) {
  if (!(options.acceleration_scale > 0.0)) {
    Fail(source, "RobotOptions::acceleration_scale must be positive");
  }
  auto impl = std::make_unique<RobotModel::Impl>();
  impl->name = model.getName();

  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) Fail(source, "the URDF has no root link");

  std::string base_name = options.base_link.empty() ? root->name : options.base_link;
  if (!model.getLink(base_name)) {
    Fail(source, "base_link '" + base_name + "' is not a link of the URDF");
  }
  std::string tcp_name = options.tcp_link;
  if (tcp_name.empty()) {
    for (const char* candidate : {"panda_tcp", "tcp", "tool0"}) {
      if (model.getLink(candidate)) {
        tcp_name = candidate;
        break;
      }
    }
    if (tcp_name.empty()) {
      Fail(source,
           "no tool link: the URDF has none of the links panda_tcp, tcp, tool0; add one or name "
           "it in RobotOptions::tcp_link");
    }
  } else if (!model.getLink(tcp_name)) {
    Fail(source, "tcp_link '" + tcp_name + "' is not a link of the URDF");
  }

  // The chain: walk up from the tool to the base.
  std::vector<urdf::JointConstSharedPtr> chain_joints;
  for (urdf::LinkConstSharedPtr link = model.getLink(tcp_name); link->name != base_name;) {
    if (!link->parent_joint) {
      Fail(source, "no chain from base_link '" + base_name + "' to tool link '" + tcp_name +
                       "': the tool is not below the base");
    }
    chain_joints.push_back(link->parent_joint);
    link = model.getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(chain_joints.begin(), chain_joints.end());

  // Fingers: named, or found by the naming convention.
  std::vector<std::string> finger_names = options.finger_joints;
  if (finger_names.empty()) {
    for (const auto& [name, joint] : model.joints_) {
      if (joint->type == urdf::Joint::PRISMATIC && name.find("finger_joint") != std::string::npos) {
        finger_names.push_back(name);
      }
    }
  }
  std::map<std::string, int> finger_index;
  for (const std::string& name : finger_names) {
    const urdf::JointConstSharedPtr joint = model.getJoint(name);
    if (!joint) Fail(source, "finger joint '" + name + "' is not a joint of the URDF");
    if (joint->type != urdf::Joint::PRISMATIC) {
      Fail(source,
           "finger joint " + name + " must be prismatic, not " + JointTypeName(joint->type));
    }
    if (!joint->limits || !(joint->limits->upper > 0.0) || !(joint->limits->lower <= 0.0 + 1e-12)) {
      Fail(source, "finger joint " + name +
                       ": <limit> must run from 0 (closed) to the opening of one finger (> 0)");
    }
    finger_index[name] = static_cast<int>(impl->fingers.size());
    impl->fingers.push_back({name, joint->limits->upper, 0.0});
  }
  for (const Finger& finger : impl->fingers) impl->max_opening += finger.upper;
  for (Finger& finger : impl->fingers) finger.share = finger.upper / impl->max_opening;

  // KDL chain, built as kdl_parser does (segment tip = the joint's origin, the joint's axis
  // expressed in the parent frame), and the chain's joint table.
  std::map<std::string, int> chain_index;
  for (const urdf::JointConstSharedPtr& joint : chain_joints) {
    const std::string where = "joint " + joint->name;
    if (finger_index.contains(joint->name)) {
      Fail(source, where + " is a finger joint but lies on the chain from base to tool");
    }
    const KDL::Frame origin = ToKdl(joint->parent_to_joint_origin_transform);
    KDL::Joint kdl_joint(joint->name, KDL::Joint::None);
    switch (joint->type) {
      case urdf::Joint::FIXED:
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        if (joint->mimic) Fail(source, where + ": mimic joints are not supported on the chain");
        KDL::Vector axis(joint->axis.x, joint->axis.y, joint->axis.z);
        if (axis.Norm() < 1e-9) Fail(source, where + ": <axis> is zero");
        axis.Normalize();
        kdl_joint = KDL::Joint(
            joint->name, origin.p, origin.M * axis,
            joint->type == urdf::Joint::PRISMATIC ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
        chain_index[joint->name] = static_cast<int>(impl->joints.size());
        impl->joints.push_back(ChainJointInfo(*joint, options.acceleration_scale, source));
        break;
      }
      default:
        Fail(source, where + ": " + JointTypeName(joint->type) +
                         " joints are not supported on the chain from base to tool");
    }
    impl->chain.addSegment(KDL::Segment(joint->child_link_name, kdl_joint, origin));
  }
  if (impl->joints.empty()) {
    Fail(source, "the chain from '" + base_name + "' to '" + tcp_name + "' has no moving joint");
  }

  // The whole tree, parents first, for LinkPoses.
  std::map<std::string, int> tree_index;
  std::vector<urdf::LinkConstSharedPtr> stack = {root};
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    TreeLink node;
    node.name = link->name;
    if (const urdf::JointConstSharedPtr& joint = link->parent_joint) {
      node.parent = tree_index.at(joint->parent_link_name);
      node.joint = joint->name;
      node.origin = ToEigen(joint->parent_to_joint_origin_transform);
      Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (Movable(*joint) && axis.norm() < 1e-9) {
        Fail(source, "joint " + joint->name + ": <axis> is zero");
      }
      node.axis = Movable(*joint) ? axis.normalized() : Eigen::Vector3d::UnitZ();
      if (auto it = chain_index.find(joint->name); it != chain_index.end()) {
        node.motion = joint->type == urdf::Joint::PRISMATIC ? Motion::kChainPrismatic
                                                            : Motion::kChainRevolute;
        node.index = it->second;
      } else if (auto f = finger_index.find(joint->name); f != finger_index.end()) {
        node.motion = Motion::kFinger;
        node.index = f->second;
      } else if (Movable(*joint)) {
        node.motion = Motion::kUnsupported;
      }
    }
    tree_index[node.name] = static_cast<int>(impl->tree.size());
    impl->tree.push_back(node);
    // Reverse, so that children come out of the stack in urdfdom's order.
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it) {
      stack.push_back(*it);
    }
  }

  // Between the root and the base: fixed joints, or the mount's prismatic and revolute joints (a
  // mobile base's x, y and yaw, a torso lift), root first. Their values place the arm for a
  // whole motion (set_mount); the planner never moves them.
  impl->base_index = tree_index.at(base_name);
  {
    std::vector<int> path;
    for (int up = impl->base_index; impl->tree[up].parent >= 0; up = impl->tree[up].parent) {
      path.push_back(up);
    }
    std::reverse(path.begin(), path.end());
    for (const int node_index : path) {
      TreeLink& node = impl->tree[node_index];
      if (node.motion == Motion::kFixed) continue;
      const urdf::JointConstSharedPtr joint = model.getJoint(node.joint);
      if (node.motion != Motion::kUnsupported ||
          (joint->type != urdf::Joint::PRISMATIC && joint->type != urdf::Joint::REVOLUTE &&
           joint->type != urdf::Joint::CONTINUOUS) ||
          joint->mimic) {
        Fail(source, "joint " + node.joint + " above base_link '" + base_name +
                         "' must be fixed, prismatic, revolute or continuous (a mount joint)");
      }
      node.motion = joint->type == urdf::Joint::PRISMATIC ? Motion::kMountPrismatic
                                                          : Motion::kMountRevolute;
      node.index = static_cast<int>(impl->mount_joints.size());
      JointInfo info = ChainJointInfo(*joint, options.acceleration_scale, source);
      // A base turns as far as it likes: a continuous mount joint has no limits.
      if (joint->type == urdf::Joint::CONTINUOUS) {
        info.lower = -std::numeric_limits<double>::infinity();
        info.upper = std::numeric_limits<double>::infinity();
      }
      impl->mount_joints.push_back(info);
    }
    impl->mount = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(impl->mount_joints.size()));
    for (std::size_t i = 0; i < impl->mount_joints.size(); ++i) {
      impl->mount[static_cast<Eigen::Index>(i)] =
          std::clamp(0.0, impl->mount_joints[i].lower, impl->mount_joints[i].upper);
    }
  }

  // Links with collision geometry, and what moves them.
  for (size_t i = 0; i < impl->tree.size(); ++i) {
    TreeLink& node = impl->tree[i];
    LinkInfo info;
    info.name = node.name;
    info.collisions = PrimitivesOf(*model.getLink(node.name), source);
    if (info.collisions.empty()) continue;
    for (int up = static_cast<int>(i); up >= 0; up = impl->tree[up].parent) {
      const TreeLink& above = impl->tree[up];
      if (above.motion == Motion::kUnsupported) {
        Fail(source, "link " + node.name + " has collision geometry but is moved by joint " +
                         above.joint +
                         ", which is neither on the chain from base to tool nor a finger joint");
      }
      if (above.motion == Motion::kFinger) info.finger = true;
      if (info.parent_joint < 0 &&
          (above.motion == Motion::kChainRevolute || above.motion == Motion::kChainPrismatic)) {
        info.parent_joint = above.index;
      }
    }
    node.collision = static_cast<int>(impl->links.size());
    impl->links.push_back(std::move(info));
  }
  // Collision links are checked above; links without geometry may still sit below a joint that
  // is neither chain nor finger (a sensor mount, say): they are simply never reported.

  const int dof = static_cast<int>(impl->joints.size());
  Eigen::VectorXd lower(dof);
  Eigen::VectorXd upper(dof);
  for (int i = 0; i < dof; ++i) {
    lower[i] = impl->joints[i].lower;
    upper[i] = impl->joints[i].upper;
  }
  impl->home = PandaReadyPose(impl->joints).value_or(Eigen::VectorXd::Zero(dof));
  impl->home = impl->home.cwiseMax(lower).cwiseMin(upper);
  impl->root_in_base = impl->BaseInRoot().inverse();
  impl->base_pose = RobotModel::DefaultBasePose(0.9);

  // How deep a grasp reaches: from the TCP back to where the fingers are mounted.
  if (!impl->fingers.empty()) {
    const std::vector<Eigen::Isometry3d> poses = impl->TreePoses(impl->home, 0.0);
    const int tcp = tree_index.at(tcp_name);
    for (size_t i = 0; i < impl->tree.size(); ++i) {
      if (impl->tree[i].motion != Motion::kFinger) continue;
      const Eigen::Vector3d mount =
          poses[impl->tree[i].parent] * impl->tree[i].origin.translation();
      const Eigen::Vector3d in_tcp = poses[tcp].inverse() * mount;
      impl->finger_length = std::max(impl->finger_length, -in_tcp.z());
    }
  }

  // Pairs that may touch. Rigid groups: links joined by fixed joints move as one body.
  std::vector<int> group(impl->tree.size());
  for (size_t i = 0; i < impl->tree.size(); ++i) {
    const TreeLink& node = impl->tree[i];
    group[i] = node.parent >= 0 && node.motion == Motion::kFixed ? group[node.parent]
                                                                 : static_cast<int>(i);
  }
  // A group's parent group: the group its first link hangs from through one moving joint.
  auto parent_group = [&](int g) {
    const int parent = impl->tree[g].parent;
    return parent < 0 ? -1 : group[parent];
  };
  std::vector<int> link_tree(impl->links.size());
  for (size_t i = 0; i < impl->tree.size(); ++i) {
    if (impl->tree[i].collision >= 0) link_tree[impl->tree[i].collision] = static_cast<int>(i);
  }
  std::set<std::pair<int, int>> allowed;
  for (size_t a = 0; a < impl->links.size(); ++a) {
    for (size_t b = a + 1; b < impl->links.size(); ++b) {
      const int ga = group[link_tree[a]];
      const int gb = group[link_tree[b]];
      if (ga == gb || parent_group(ga) == gb || parent_group(gb) == ga) {
        allowed.insert({static_cast<int>(a), static_cast<int>(b)});
      }
    }
  }
  // Pairs that overlap at home, with the gripper closed (the fingers touch) or open. The margin
  // keeps a collision checker with a little padding from finding home in collision.
  constexpr double kHomeMargin = 0.01;
  for (const double opening : {0.0, impl->max_opening}) {
    const std::vector<Eigen::Isometry3d> poses = impl->TreePoses(impl->home, opening);
    for (size_t a = 0; a < impl->links.size(); ++a) {
      for (size_t b = a + 1; b < impl->links.size(); ++b) {
        if (MayOverlap(impl->links[a], poses[link_tree[a]], impl->links[b], poses[link_tree[b]],
                       kHomeMargin)) {
          allowed.insert({static_cast<int>(a), static_cast<int>(b)});
        }
      }
    }
  }
  impl->allowed.assign(allowed.begin(), allowed.end());
  return impl;
}

}  // namespace

RobotModel RobotModel::FromUrdfFile(const std::string& path, const RobotOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(path, "cannot read the URDF file (missing or not readable)");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) Fail(path, "cannot read the URDF file");
  return FromUrdfString(text.str(), options, path);
}

RobotModel RobotModel::FromUrdfString(const std::string& xml, const RobotOptions& options,
                                      const std::string& source) {
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos) Fail(source, "the URDF is empty");
  const urdf::ModelInterfaceSharedPtr model = ParseUrdf(xml, source);
  return RobotModel(Build(*model, options, source));
}

RobotModel RobotModel::Panda() {
  static const RobotModel panda =
      FromUrdfString(std::string(kPandaUrdf), {}, "panda.urdf (built in)");
  return panda;
}

RobotModel RobotModel::MobilePanda() {
  static const RobotModel mobile = [] {
    RobotOptions options;
    options.base_link = "panda_link0";
    return FromUrdfString(std::string(kMobilePandaUrdf), options, "mobile_panda.urdf (built in)");
  }();
  return mobile;
}

RobotModel::RobotModel(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RobotModel::RobotModel(const RobotModel& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
RobotModel& RobotModel::operator=(const RobotModel& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

const std::string& RobotModel::name() const { return impl_->name; }
const std::vector<JointInfo>& RobotModel::joints() const { return impl_->joints; }
int RobotModel::dof() const { return static_cast<int>(impl_->joints.size()); }

Eigen::VectorXd RobotModel::lower() const {
  Eigen::VectorXd out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = impl_->joints[i].lower;
  return out;
}

Eigen::VectorXd RobotModel::upper() const {
  Eigen::VectorXd out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = impl_->joints[i].upper;
  return out;
}

Eigen::VectorXd RobotModel::max_velocity() const {
  Eigen::VectorXd out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = impl_->joints[i].max_velocity;
  return out;
}

Eigen::VectorXd RobotModel::max_acceleration() const {
  Eigen::VectorXd out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = impl_->joints[i].max_acceleration;
  return out;
}

Eigen::VectorXd RobotModel::home() const { return impl_->home; }

void RobotModel::set_home(const Eigen::VectorXd& q) {
  impl_->CheckSize(q, "set_home");
  if (!WithinLimits(q))
    throw std::invalid_argument("RobotModel::set_home: q is outside the limits");
  impl_->home = q;
}

double RobotModel::max_opening() const { return impl_->max_opening; }
double RobotModel::finger_length() const { return impl_->finger_length; }

const Eigen::Isometry3d& RobotModel::base_pose() const { return impl_->base_pose; }
void RobotModel::set_base_pose(const Eigen::Isometry3d& pose) { impl_->base_pose = pose; }

const std::vector<JointInfo>& RobotModel::mount_joints() const { return impl_->mount_joints; }
const Eigen::VectorXd& RobotModel::mount() const { return impl_->mount; }

Eigen::Isometry3d RobotModel::root_pose() const {
  return impl_->base_pose * impl_->root_in_base;
}

void RobotModel::set_mount(const Eigen::VectorXd& values, const Eigen::Isometry3d& root_pose) {
  if (values.size() != impl_->mount.size()) {
    throw std::invalid_argument("RobotModel::set_mount: " + std::to_string(values.size()) +
                                " values for " + std::to_string(impl_->mount.size()) +
                                " mount joints");
  }
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const JointInfo& j = impl_->mount_joints[static_cast<std::size_t>(i)];
    if (!(values[i] >= j.lower - 1e-9 && values[i] <= j.upper + 1e-9)) {
      throw std::invalid_argument("RobotModel::set_mount: " + j.name + " = " +
                                  std::to_string(values[i]) + " is outside [" +
                                  std::to_string(j.lower) + ", " + std::to_string(j.upper) + "]");
    }
  }
  impl_->mount = values;
  const Eigen::Isometry3d base_in_root = impl_->BaseInRoot();
  impl_->root_in_base = base_in_root.inverse();
  impl_->base_pose = root_pose * base_in_root;
}

Eigen::Isometry3d RobotModel::DefaultBasePose(double table_length) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(-0.5 * table_length + 0.05, 0.0, 0.0);
  return pose;
}

scene::Polygon2 RobotModel::BaseFootprint() const {
  // Points whose hull holds each primitive's shadow: box corners, the rims of a cylinder, rings
  // of horizontal circles for spheres and capsule caps (their shadows are discs).
  constexpr int kSegments = 24;
  std::vector<scene::Point2> shadow;
  const auto ring = [&](const Eigen::Vector3d& center, const Eigen::Vector3d& u,
                        const Eigen::Vector3d& v, double radius) {
    for (int k = 0; k < kSegments; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kSegments;
      const Eigen::Vector3d p = center + radius * (std::cos(a) * u + std::sin(a) * v);
      shadow.push_back(p.head<2>());
    }
  };
  // The polygon's edges must not cut into the circle they stand for.
  const double circumscribe = 1.0 / std::cos(std::numbers::pi / kSegments);
  const std::vector<Eigen::Isometry3d> poses = LinkPoses(home(), 0.0);
  for (std::size_t i = 0; i < impl_->links.size(); ++i) {
    if (impl_->links[i].parent_joint != -1) continue;
    for (const Primitive& primitive : impl_->links[i].collisions) {
      const Eigen::Isometry3d pose = poses[i] * primitive.origin;
      const double half = 0.5 * primitive.size.y();
      switch (primitive.kind) {
        case Primitive::Kind::kBox:
          for (int corner = 0; corner < 8; ++corner) {
            const Eigen::Vector3d local(corner & 1 ? 0.5 : -0.5, corner & 2 ? 0.5 : -0.5,
                                        corner & 4 ? 0.5 : -0.5);
            shadow.push_back((pose * local.cwiseProduct(primitive.size)).head<2>());
          }
          break;
        case Primitive::Kind::kCylinder:
          for (const double end : {-half, half})
            ring(pose * Eigen::Vector3d(0, 0, end), pose.linear().col(0), pose.linear().col(1),
                 primitive.size.x() * circumscribe);
          break;
        case Primitive::Kind::kCapsule:
          for (const double end : {-half, half})
            ring(pose * Eigen::Vector3d(0, 0, end), Eigen::Vector3d::UnitX(),
                 Eigen::Vector3d::UnitY(), primitive.size.x() * circumscribe);
          break;
        case Primitive::Kind::kSphere:
          ring(pose.translation(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
               primitive.size.x() * circumscribe);
          break;
        case Primitive::Kind::kConvex:
          for (const Eigen::Vector3d& p : primitive.points) shadow.push_back((pose * p).head<2>());
          break;
      }
    }
  }
  if (shadow.size() < 3) return {};
  return scene::ConvexHull2(shadow);
}

Eigen::Isometry3d RobotModel::ToolPose(const Eigen::VectorXd& q) const {
  impl_->CheckSize(q, "ToolPose");
  // Solvers are cheap to make and hold scratch state: one per call keeps const calls
  // thread-safe.
  KDL::ChainFkSolverPos_recursive solver(impl_->chain);
  KDL::JntArray joints(dof());
  joints.data = q;
  KDL::Frame tool;
  solver.JntToCart(joints, tool);
  return impl_->base_pose * ToEigen(tool);
}

Eigen::MatrixXd RobotModel::Jacobian(const Eigen::VectorXd& q) const {
  impl_->CheckSize(q, "Jacobian");
  KDL::ChainJntToJacSolver solver(impl_->chain);
  KDL::JntArray joints(dof());
  joints.data = q;
  KDL::Jacobian jacobian(dof());
  solver.JntToJac(joints, jacobian);
  // KDL's Jacobian is in the base frame with the TCP as reference point; only the rotation of
  // the base changes it.
  const Eigen::Matrix3d r = impl_->base_pose.linear();
  Eigen::MatrixXd out(6, dof());
  out.topRows<3>() = r * jacobian.data.topRows<3>();
  out.bottomRows<3>() = r * jacobian.data.bottomRows<3>();
  return out;
}

std::vector<Eigen::Isometry3d> RobotModel::LinkPoses(const Eigen::VectorXd& q,
                                                     double opening) const {
  impl_->CheckSize(q, "LinkPoses");
  const std::vector<Eigen::Isometry3d> tree = impl_->TreePoses(q, opening);
  std::vector<Eigen::Isometry3d> out(impl_->links.size());
  for (size_t i = 0; i < impl_->tree.size(); ++i) {
    if (impl_->tree[i].collision >= 0) out[impl_->tree[i].collision] = tree[i];
  }
  return out;
}

const std::vector<LinkInfo>& RobotModel::links() const { return impl_->links; }

const std::vector<std::pair<int, int>>& RobotModel::allowed_self_contacts() const {
  return impl_->allowed;
}

bool RobotModel::WithinLimits(const Eigen::VectorXd& q, double tolerance) const {
  impl_->CheckSize(q, "WithinLimits");
  for (int i = 0; i < dof(); ++i) {
    if (!(q[i] >= impl_->joints[i].lower - tolerance &&
          q[i] <= impl_->joints[i].upper + tolerance)) {
      return false;
    }
  }
  return true;
}

}  // namespace placewise::arm
