#include <placewise/arm/executor.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <functional>

#include <placewise/arm/collision.h>
#include <placewise/scene/polygon.h>

namespace placewise::arm {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr const char* kTable = "table";
constexpr const char* kHeld = "held object";

double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

Eigen::Isometry3d Translation(const Eigen::Vector3d& t) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = t;
  return pose;
}

// The object's collision primitives in its frame (bottom centre, z up). Containers are hollow —
// a floor and a ring of wall segments — so that what goes inside and the fingers that put it
// there fit; everything else is its box, its round cylinder, its rounded top (an ellipsoid), or
// its footprint extruded.
std::vector<Primitive> ObjectShapes(const scene::Object& object) {
  const double height = object.height();
  const Eigen::Vector3d size = object.shape.size;
  if (object.is_container()) {
    const scene::ContainerSpec& c = *object.container;
    const double floor = std::max(0.003, height - c.depth);
    const double opening = std::min(c.opening.x(), c.opening.y());
    const double outer = std::min(size.x(), size.y());
    const double wall = std::max(0.004, 0.5 * (outer - opening));
    const double ring = 0.5 * opening + 0.5 * wall;
    const Eigen::Vector3d center(c.center.x(), c.center.y(), 0.0);
    std::vector<Primitive> out;
    out.push_back(Primitive::Cylinder(0.5 * outer, floor,
                                      Translation(center + Eigen::Vector3d(0, 0, 0.5 * floor))));
    constexpr int kSegments = 12;
    const double length = 2.0 * kPi * ring / kSegments * 1.05;
    for (int k = 0; k < kSegments; ++k) {
      const double angle = 2.0 * kPi * k / kSegments;
      Eigen::Isometry3d at =
          Translation(center + Eigen::Vector3d(ring * std::cos(angle), ring * std::sin(angle),
                                               floor + 0.5 * (height - floor)));
      at.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      out.push_back(Primitive::Box({wall, length, height - floor}, at));
    }
    return out;
  }
  const Eigen::Isometry3d middle = Translation({0.0, 0.0, 0.5 * height});
  switch (object.shape.kind) {
    case scene::ShapeKind::kBox:
      return {Primitive::Box({size.x(), size.y(), height}, middle)};
    case scene::ShapeKind::kCylinder:
      // A round footprint is an FCL cylinder; an elliptic one (a marker, a mustard bottle) is
      // its footprint polygon extruded, not the circle around it.
      if (object.model->rotation_invariant)
        return {Primitive::Cylinder(0.5 * std::max(size.x(), size.y()), height, middle)};
      break;
    case scene::ShapeKind::kEllipsoid: {
      // A fruit: upright walls up to its middle, then the upper half of the ellipsoid in rings
      // of 16 points (grown 3 % so the hull's facets lie outside it), so a hand may pass closer
      // over its top than over the prism of its footprint.
      constexpr int kRing = 16;
      const double grow = 1.03 / std::cos(kPi / kRing);
      const double half = 0.5 * height;
      std::vector<Eigen::Vector3d> points;
      auto ring = [&](double z, double scale) {
        for (int k = 0; k < kRing; ++k) {
          const double a = 2.0 * kPi * k / kRing;
          points.emplace_back(0.5 * size.x() * scale * std::cos(a),
                              0.5 * size.y() * scale * std::sin(a), z);
        }
      };
      ring(0.0, grow);
      for (const double degrees : {0.0, 20.0, 40.0, 60.0, 75.0, 87.0}) {
        const double lat = degrees * kPi / 180.0;
        ring(std::min(height, half + half * std::sin(lat) * 1.01), std::cos(lat) * grow);
      }
      return {Primitive::Convex(std::move(points))};
    }
    default:
      break;
  }
  std::vector<Eigen::Vector3d> points;
  for (const scene::Point2& p : object.model->footprint) {
    points.emplace_back(p.x(), p.y(), 0.0);
    points.emplace_back(p.x(), p.y(), height);
  }
  return {Primitive::Convex(std::move(points))};
}

bool IsFinger(const LinkInfo& link) { return link.finger; }

// What `object` is lifted from: "table" or the support / container it rests on.
std::string SupportOf(const scene::Scene& scene, const scene::Object& object) {
  const scene::Resting r = scene.RestingOn(object);
  return r.kind == scene::Resting::Kind::kTable ? std::string(kTable) : r.id;
}

// How wide the fingers open around an object to grasp or release it: 5 mm more than it on each
// side, within what the gripper can do.
double ApproachOpening(const Grasp& grasp, double max_opening) {
  return std::min(max_opening, grasp.width + 0.01);
}

}  // namespace

// The collision world of one pick or place: the table and the scene's objects as static bodies,
// the robot's links and the held object as moving ones.
struct MotionExecutor::Plan {
  const RobotModel& robot;
  CollisionWorld world;
  std::vector<std::string> link_names;
  int held_index = -1;
  std::optional<Grasp> grasp;  // of the held object, when one is attached
  double opening = 0.0;

  Plan(const RobotModel& r, const scene::Scene& scene, double table_thickness) : robot(r) {
    world.AddStatic(kTable,
                    {Primitive::Box({scene.table.size.x(), scene.table.size.y(), table_thickness},
                                    Translation({0.0, 0.0, -0.5 * table_thickness}))},
                    Eigen::Isometry3d::Identity());
    for (const scene::Object& o : scene.objects)
      world.AddStatic(o.id, ObjectShapes(o), ObjectPose(o));
    for (const LinkInfo& link : robot.links()) {
      world.AddMoving(link.name, link.collisions);
      link_names.push_back(link.name);
    }
    held_index = world.AddMoving(kHeld, {});
    for (const auto& [a, b] : robot.allowed_self_contacts())
      world.Allow(link_names[a], link_names[b]);
    // The base stands on the table (or at its edge).
    for (const LinkInfo& link : robot.links()) {
      if (link.parent_joint < 0) world.Allow(link.name, kTable);
    }
  }

  void Attach(const scene::Object& object, const Grasp& g) {
    world.SetMovingShapes(held_index, ObjectShapes(object));
    grasp = g;
    for (const LinkInfo& link : robot.links()) {
      if (IsFinger(link) || link.name.find("hand") != std::string::npos)
        world.Allow(link.name, kHeld);
    }
  }
  void Detach() {
    world.SetMovingShapes(held_index, {});
    grasp.reset();
  }
  // Fingers may touch `id` (at a grasp or a release) until Forbid.
  void AllowFingers(const std::string& id) {
    for (const LinkInfo& link : robot.links()) {
      if (IsFinger(link)) world.Allow(link.name, id);
    }
  }
  void ForbidFingers(const std::string& id) {
    for (const LinkInfo& link : robot.links()) {
      if (IsFinger(link)) world.Disallow(link.name, id);
    }
  }

  std::vector<Eigen::Isometry3d> Poses(const Eigen::VectorXd& q) const {
    std::vector<Eigen::Isometry3d> poses = robot.LinkPoses(q, opening);
    if (grasp) {
      poses.push_back(robot.ToolPose(q) * grasp->tcp_in_object.inverse());
    } else {
      poses.push_back(Eigen::Isometry3d::Identity());
    }
    return poses;
  }
  bool Valid(const Eigen::VectorXd& q) const {
    return robot.WithinLimits(q) && !world.InCollision(Poses(q));
  }
  std::string Blocker(const Eigen::VectorXd& q) const {
    Contact c;
    if (!world.InCollision(Poses(q), &c)) return "";
    return c.a + " would touch " + c.b;
  }
  std::function<bool(const Eigen::VectorXd&)> Validity() const {
    return [this](const Eigen::VectorXd& q) { return Valid(q); };
  }
};

// The grasps a pick tries, in order: those for a far object that leave the wrist nearest the
// shoulder first, at most max_grasps.
void MotionExecutor::Limit(std::vector<Grasp>& grasps, const Eigen::Isometry3d& object_pose) const {
  OrderForReach(grasps, object_pose, Shoulder());
  if (static_cast<int>(grasps.size()) > options_.max_grasps) grasps.resize(options_.max_grasps);
}

// The world while `object` is lifted: it is in the hand (Attach a grasp before use), no longer
// on the table, and may brush its support and what it stands against as it leaves them.
MotionExecutor::Plan MotionExecutor::LiftWorld(const scene::Scene& scene,
                                               const scene::Object& object) const {
  Plan lifted(robot_, scene, options_.table_thickness);
  lifted.world.RemoveStatic(object.id);
  const std::string support = SupportOf(scene, object);
  lifted.world.Allow(kHeld, support);
  // Out of a container the fingers, closed on the object, slide up its inner wall.
  if (const scene::Object* container = scene.Find(support); container && container->is_container())
    lifted.AllowFingers(support);
  // What it stands against (a fruit beside it in a bowl, within 5 mm): lifted straight up it
  // slides past them.
  for (const scene::Object& o : scene.objects) {
    if (o.id == object.id || o.top() <= object.position.z() || o.position.z() >= object.top())
      continue;
    if (scene::SignedDistance(o.Footprint(), object.Footprint()) < 0.005)
      lifted.world.Allow(kHeld, o.id);
  }
  return lifted;
}

// The world while the held object is carried: attached to the hand by its grasp.
MotionExecutor::Plan MotionExecutor::CarryWorld(const scene::Scene& scene) const {
  return CarryWorld(scene, *grasp_, opening_);
}

MotionExecutor::Plan MotionExecutor::CarryWorld(const scene::Scene& scene, const Grasp& grasp,
                                                double opening) const {
  Plan plan(robot_, scene, options_.table_thickness);
  plan.opening = opening;
  plan.Attach(*scene.held, grasp);
  return plan;
}

// Where the arm's reach is measured from: the second joint's axis, above the base (the Panda's
// shoulder is 0.333 m up).
Eigen::Vector3d MotionExecutor::Shoulder() const {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot_.dof());
  const std::vector<Eigen::Isometry3d> links = robot_.LinkPoses(zero, 0.0);
  // The shoulder: the origin of the first link the second arm joint moves (the mount's links,
  // moved by no planned joint, come first on a mobile robot).
  for (std::size_t i = 0; i < robot_.links().size() && i < links.size(); ++i) {
    if (robot_.links()[i].parent_joint == 1) return links[i].translation();
  }
  return robot_.base_pose().translation();
}

// A joint-space move with OMPL against padded shapes; when the start or the goal itself lies
// within the padding of something (a grasp close to a neighbour), against the exact shapes.
JointPath MotionExecutor::Transit(Plan& plan, const Eigen::VectorXd& from,
                                  const Eigen::VectorXd& to) const {
  plan.world.set_padding(options_.transit_padding);
  const bool padded_ends = plan.Valid(from) && plan.Valid(to);
  JointPath path;
  if (padded_ends) {
    path =
        PlanJointPath(from, to, robot_.lower(), robot_.upper(), plan.Validity(), options_.planner);
  }
  plan.world.set_padding(0.0);
  if (!padded_ends) {
    path =
        PlanJointPath(from, to, robot_.lower(), robot_.upper(), plan.Validity(), options_.planner);
  }
  return path;
}

MotionExecutor::MotionExecutor(RobotModel robot, ExecutorOptions options)
    : robot_(std::move(robot)),
      options_(std::move(options)),
      ik_(robot_, options_.ik),
      q_(robot_.home()),
      opening_(robot_.max_opening()),
      faults_(options_.fault_seed) {}

execution::Outcome MotionExecutor::PickHere(scene::Scene& scene, const std::string& id,
                                            const Grasp* only) {
  const auto start = Clock::now();
  execution::Outcome out;
  const auto it = std::find_if(scene.objects.begin(), scene.objects.end(),
                               [&](const scene::Object& o) { return o.id == id; });
  if (it == scene.objects.end())
    return {execution::Outcome::Status::kFailed, id + " is not on the table", 0.0};
  if (scene.held)
    return {execution::Outcome::Status::kFailed, "the hand already holds " + scene.held->id, 0.0};
  const scene::Object object = *it;
  std::vector<Grasp> grasps = GraspsFor(object, robot_.max_opening(), options_.grasps);
  if (grasps.empty()) {
    return {execution::Outcome::Status::kFailed,
            object.graspable
                ? id + " is too large for the gripper (it opens " +
                      std::to_string(static_cast<int>(std::lround(robot_.max_opening() * 1000))) +
                      " mm)"
                : id + " cannot be grasped",
            0.0};
  }
  if (only) {
    grasps = {*only};
  } else {
    Limit(grasps, ObjectPose(object));
  }
  Plan plan(robot_, scene, options_.table_thickness);
  plan.opening = robot_.max_opening();
  if (!plan.Valid(q_)) {
    return {execution::Outcome::Status::kFailed,
            "the arm's start configuration is in collision (" + plan.Blocker(q_) + ")", Ms(start)};
  }
  const Eigen::Isometry3d object_pose = ObjectPose(object);
  bool reachable = false;
  // How far the best attempt got, for the reason: 0 the grasp collides, 1 the approach or the
  // lift does, 2 no path to the pre-grasp.
  int depth = -1;
  std::string reason;
  auto failed = [&](int level, std::string why) {
    if (level > depth) {
      depth = level;
      reason = std::move(why);
    }
  };
  // The world while lifting: the object in the hand, allowed to brush what it leaves.
  Plan lifted = LiftWorld(scene, object);
  for (const Grasp& grasp : grasps) {
    const Eigen::Isometry3d at = object_pose * grasp.tcp_in_object;
    const Eigen::Isometry3d before = at * Translation({0.0, 0.0, -options_.approach_distance});
    // Open just wider than the object: neighbours may stand a centimetre away.
    plan.opening = ApproachOpening(grasp, robot_.max_opening());
    const std::vector<Eigen::VectorXd> grips = ik_.Solve(at, q_);
    if (!grips.empty()) reachable = true;
    for (const Eigen::VectorXd& grip : grips) {
      plan.AllowFingers(id);
      const bool free = plan.Valid(grip);
      if (!free) failed(0, plan.Blocker(grip));
      // The approach, found backwards from the grasp (so it ends exactly in the grasp
      // configuration): straight out along the approach direction to the pre-grasp.
      const auto out_line =
          free ? CartesianLine(robot_, ik_, grip, before, plan.Validity()) : std::nullopt;
      plan.ForbidFingers(id);
      if (!free) continue;
      if (!out_line) {
        failed(1, "the straight approach to the grasp collides or leaves the arm's reach");
        continue;
      }
      if (!plan.Valid(out_line->back())) {
        failed(1, "at the pre-grasp " + plan.Blocker(out_line->back()));
        continue;
      }
      const std::vector<Eigen::VectorXd> approach(out_line->rbegin(), out_line->rend());
      lifted.opening = grasp.width;
      lifted.Attach(object, grasp);
      const Eigen::Isometry3d above = Translation({0.0, 0.0, options_.lift_height}) * at;
      const auto lift = CartesianLine(robot_, ik_, grip, above, lifted.Validity());
      if (!lift) {
        failed(1, "lifting " + id + " straight up collides or leaves the arm's reach");
        continue;
      }
      const JointPath transit = Transit(plan, q_, approach.front());
      if (!transit.solved) {
        failed(2, transit.message);
        continue;
      }
      // Done: record the motions and update the world.
      const Eigen::VectorXd vmax = robot_.max_velocity();
      const Eigen::VectorXd amax = robot_.max_acceleration();
      opening_ = ApproachOpening(grasp, robot_.max_opening());
      Record("pick " + id + ": move to the pre-grasp",
             TimeParameterize(transit.waypoints, vmax, amax));
      Record("pick " + id + ": approach", TimeParameterize(approach, vmax, amax));
      RecordGripper("pick " + id + ": close the gripper", grip, grasp.width);
      Record("pick " + id + ": lift", TimeParameterize(*lift, vmax, amax));
      q_ = lift->back();
      out.planning_ms = Ms(start);
      if (options_.grasp_slip_probability > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(
                                                       faults_) < options_.grasp_slip_probability) {
        // The object slipped out while lifting: it falls back where it stood; the hand is empty.
        opening_ = robot_.max_opening();
        return {execution::Outcome::Status::kFailed,
                "grasp of " + id + " failed: it slipped out of the gripper", out.planning_ms};
      }
      grasp_ = grasp;
      held_id_ = id;
      origin_ = Origin{object.position, object.yaw};
      scene.held = object;
      scene.objects.erase(std::find_if(scene.objects.begin(), scene.objects.end(),
                                       [&](const scene::Object& o) { return o.id == id; }));
      return out;
    }
  }
  out.planning_ms = Ms(start);
  if (!reachable) {
    out.status = execution::Outcome::Status::kUnreachable;
    out.reason = id + " is out of reach";
  } else if (depth == 2) {
    out.status = execution::Outcome::Status::kNoPath;
    out.reason = "no collision-free path to pick " + id + " (" + reason + ")";
  } else if (depth == 1) {
    out.status = execution::Outcome::Status::kNoPath;
    out.reason = "no collision-free way to grasp " + id + " (" + reason + ")";
  } else {
    out.status = execution::Outcome::Status::kNoPath;
    out.reason = "every grasp of " + id + " collides" + (reason.empty() ? "" : " (" + reason + ")");
  }
  return out;
}

namespace {

// Yaws that give the same footprint as `yaw`: any turn for a disc, a half turn for a box.
std::vector<double> EquivalentYaws(const scene::Object& object, double yaw) {
  std::vector<double> out = {yaw};
  if (object.model->rotation_invariant) {
    for (int k = 1; k < 8; ++k) out.push_back(yaw + k * kPi / 4.0);
  } else if (object.model->half_turn_symmetric) {
    out.push_back(yaw + kPi);
  }
  return out;
}

// What the object will rest on at `position`: the table, a support or a container, and in a
// container what is already inside (contents may touch).
std::vector<std::string> RestingContacts(const scene::Scene& scene, const scene::Object& held,
                                         const Eigen::Vector3d& position, double yaw) {
  scene::Scene after = scene;
  scene::Object placed = held;
  placed.position = position;
  placed.yaw = yaw;
  after.objects.push_back(placed);
  const scene::Resting r = after.RestingOn(after.objects.back());
  std::vector<std::string> out;
  if (r.kind == scene::Resting::Kind::kTable || r.kind == scene::Resting::Kind::kNothing) {
    out.push_back(kTable);
    return out;
  }
  out.push_back(r.id);
  for (const scene::Object& o : scene.objects) {
    if (o.id == r.id) continue;
    const scene::Resting inner = scene.RestingOn(o);
    if (inner.kind == scene::Resting::Kind::kInside && inner.id == r.id) out.push_back(o.id);
    // A layer below: the object may rest on its top.
    if (std::abs(o.top() - position.z()) <= scene::kHeightTolerance) out.push_back(o.id);
  }
  return out;
}

}  // namespace

std::string MotionExecutor::Collision(const scene::Scene& scene, const Eigen::VectorXd& q) const {
  Plan plan(robot_, scene, options_.table_thickness);
  plan.opening = opening_;
  Adopt(scene);
  if (scene.held && grasp_) plan.Attach(*scene.held, *grasp_);
  if (!robot_.WithinLimits(q)) return "the configuration is outside the joint limits";
  return plan.Blocker(q);
}

void MotionExecutor::Adopt(const scene::Scene& scene) const {
  if (!scene.held) return;
  if (grasp_ && held_id_ == scene.held->id) return;
  const std::vector<Grasp> grasps = GraspsFor(*scene.held, robot_.max_opening(), options_.grasps);
  grasp_.reset();
  held_id_ = scene.held->id;
  if (grasps.empty()) return;
  grasp_ = grasps.front();
  opening_ = grasp_->width;
}

bool MotionExecutor::CanPickHere(const scene::Scene& scene, const std::string& id,
                                 const Grasp* only) const {
  const scene::Object* object = scene.Find(id);
  if (!object || scene.held) return false;
  Plan plan(robot_, scene, options_.table_thickness);
  Plan lifted = LiftWorld(scene, *object);
  const Eigen::Isometry3d object_pose = ObjectPose(*object);
  std::vector<Grasp> grasps;
  if (only) {
    grasps = {*only};
  } else {
    grasps = GraspsFor(*object, robot_.max_opening(), options_.grasps);
    Limit(grasps, object_pose);
  }
  for (const Grasp& grasp : grasps) {
    const Eigen::Isometry3d at = object_pose * grasp.tcp_in_object;
    const Eigen::Isometry3d before = at * Translation({0.0, 0.0, -options_.approach_distance});
    const Eigen::Isometry3d above = Translation({0.0, 0.0, options_.lift_height}) * at;
    plan.opening = ApproachOpening(grasp, robot_.max_opening());
    for (const Eigen::VectorXd& q : ik_.Solve(at, q_)) {
      plan.AllowFingers(id);
      const bool free = plan.Valid(q);
      const auto out_line =
          free ? CartesianLine(robot_, ik_, q, before, plan.Validity()) : std::nullopt;
      plan.ForbidFingers(id);
      if (!out_line || !plan.Valid(out_line->back())) continue;
      lifted.opening = grasp.width;
      lifted.Attach(*object, grasp);
      if (CartesianLine(robot_, ik_, q, above, lifted.Validity())) return true;
    }
  }
  return false;
}

// The motions that put the held object down at `position` turned by `turn`: straight down to
// the release, the gripper opening, straight back along the approach. Found backwards from the
// release configuration so each line ends exactly where the next begins, checked in `plan` (the
// carry world; the allowances made here are taken back). `failed` hears why an
// attempt stopped (with how far it got).
std::optional<MotionExecutor::Release> MotionExecutor::PlanRelease(
    const scene::Scene& scene, Plan& plan, const Grasp& grasp, const Eigen::Vector3d& position,
    double turn, const std::function<void(int, const std::string&)>& failed) const {
  const scene::Object& held = *scene.held;
  const std::string& id = held.id;
  const std::vector<std::string> contacts = RestingContacts(scene, held, position, turn);
  // After the release: the object stands there, the fingers open around it.
  Release out;
  out.after = scene;
  scene::Object placed = held;
  placed.position = position;
  placed.yaw = turn;
  out.after.objects.push_back(placed);
  out.after.held.reset();
  Plan released(robot_, out.after, options_.table_thickness);
  released.opening = ApproachOpening(grasp, robot_.max_opening());
  released.AllowFingers(id);

  // Into a container the object is lowered to its place, or — when the fingers do not fit
  // inside beside it (a plum into a mug, a fruit among others in a bowl) — let go just above the
  // rim, or just above the contents piled around the place, to drop the rest.
  std::vector<double> drops = {0.0};
  const scene::Resting resting = out.after.RestingOn(out.after.objects.back());
  if (resting.kind == scene::Resting::Kind::kInside) {
    if (const scene::Object* container = out.after.Find(resting.id)) {
      double rim = container->top();
      drops.push_back(rim + 0.01 - position.z());
      const scene::Point2 centre = out.after.objects.back().FootprintCentroid();
      for (const scene::Object& o : out.after.objects) {
        if (o.id == id || o.id == container->id) continue;
        const scene::Resting r = out.after.RestingOn(o);
        if (r.kind != scene::Resting::Kind::kInside || r.id != container->id) continue;
        // Within reach of the open fingers (half the hand's width around the place).
        if (scene::PointSignedDistance(o.Footprint(), centre) < 0.1) rim = std::max(rim, o.top());
      }
      if (rim > container->top()) drops.push_back(rim + 0.01 - position.z());
    }
  }
  std::erase_if(drops, [](double d) { return d < 0.0; });
  for (const double drop : drops) {
    const Eigen::Isometry3d at =
        Translation({0.0, 0.0, drop}) * ObjectPose(position, turn) * grasp.tcp_in_object;
    const Eigen::Isometry3d above = Translation({0.0, 0.0, options_.lift_height}) * at;
    const Eigen::Isometry3d back = at * Translation({0.0, 0.0, -options_.approach_distance});
    const std::vector<Eigen::VectorXd> solutions = ik_.Solve(at, q_);
    if (!solutions.empty()) out.reachable = true;
    for (const Eigen::VectorXd& q : solutions) {
      for (const std::string& c : contacts) plan.world.Allow(kHeld, c);
      const bool free = plan.Valid(q);
      if (!free) failed(0, "at the release " + plan.Blocker(q));
      const auto up = free ? CartesianLine(robot_, ik_, q, above, plan.Validity()) : std::nullopt;
      for (const std::string& c : contacts) plan.world.Disallow(kHeld, c);
      if (!free) continue;
      if (!up) {
        failed(1, "lowering " + id + " straight down collides or leaves the arm's reach");
        continue;
      }
      if (!plan.Valid(up->back())) {
        failed(1, "above the release " + plan.Blocker(up->back()));
        continue;
      }
      if (!released.Valid(q)) {
        failed(2, "opening the gripper there: " + released.Blocker(q));
        continue;
      }
      const auto retreat = CartesianLine(robot_, ik_, q, back, released.Validity());
      if (!retreat) {
        failed(2, "the open gripper cannot back away from " + id);
        continue;
      }
      out.lower.assign(up->rbegin(), up->rend());
      out.retreat = *retreat;
      return out;
    }
  }
  return std::nullopt;
}

bool MotionExecutor::ReleasesWith(const scene::Scene& scene, const Grasp& grasp, double opening,
                                  const Eigen::Vector3d& position, double yaw) const {
  const auto ignore = [](int, const std::string&) {};
  Plan plan = CarryWorld(scene, grasp, opening);
  for (double turn : EquivalentYaws(*scene.held, yaw)) {
    if (PlanRelease(scene, plan, grasp, position, turn, ignore)) return true;
  }
  return false;
}

std::optional<Grasp> MotionExecutor::RegraspFor(const scene::Scene& scene,
                                                const Eigen::Vector3d& position,
                                                double yaw) const {
  if (regrasping_ || options_.regrasps <= 0 || !origin_ || !grasp_ || !scene.held ||
      held_id_ != scene.held->id) {
    return std::nullopt;
  }
  int tried = 0;
  std::optional<bool> put_back;
  std::optional<scene::Scene> down;  // the scene once it is put back where it was picked
  for (const Grasp& g : GraspsFor(*scene.held, robot_.max_opening(), options_.grasps)) {
    // Straight down only, and not the grasp it is held by.
    if (g.tcp_in_object.linear().col(2).z() > -0.99) continue;
    if (g.tcp_in_object.isApprox(grasp_->tcp_in_object, 1e-9)) continue;
    if (++tried > options_.regrasps) break;
    if (!ReleasesWith(scene, g, g.width, position, yaw)) continue;
    // It must also go back down where it was, held as it is, and be taken there that way.
    if (!put_back) {
      put_back = ReleasesWith(scene, *grasp_, opening_, origin_->position, origin_->yaw);
      if (!*put_back) break;
      down = scene;
      down->objects.push_back(*scene.held);
      down->objects.back().position = origin_->position;
      down->objects.back().yaw = origin_->yaw;
      down->held.reset();
    }
    if (CanPickHere(*down, scene.held->id, &g)) return g;
  }
  return std::nullopt;
}

bool MotionExecutor::CanPlaceHere(const scene::Scene& scene, const Eigen::Vector3d& position,
                                  double yaw) const {
  Adopt(scene);
  if (!scene.held || !grasp_) return false;
  return ReleasesWith(scene, *grasp_, opening_, position, yaw) ||
         RegraspFor(scene, position, yaw).has_value();
}

// Puts the held object back where it was picked and takes it again by `other`, then places it.
execution::Outcome MotionExecutor::Regrasp(scene::Scene& scene, const Grasp& other,
                                           const Eigen::Vector3d& position, double yaw) {
  const auto start = Clock::now();
  const std::string id = scene.held->id;
  const Origin back = *origin_;
  const Grasp held = *grasp_;
  const std::size_t first = motions_.size();
  regrasping_ = true;
  execution::Outcome out = PlaceHere(scene, back.position, back.yaw);
  bool again = false;
  if (out.ok()) {
    out = PickHere(scene, id, &other);
    again = out.ok();
    if (!again) {
      // Taken the old way again, it is held as before and other places may still do.
      const std::string why = out.reason;
      if (PickHere(scene, id, &held).ok()) {
        out = {execution::Outcome::Status::kNoPath,
               "could not take " + id + " another way where it was picked (" + why + ")", 0.0};
      } else {
        out = {execution::Outcome::Status::kFailed,
               "put " + id + " back where it was to take it another way, but could not take it " +
                   "again (" + why + ")",
               0.0};
      }
    }
  }
  for (std::size_t i = first; i < motions_.size(); ++i)
    motions_[i].label = "regrasp: " + motions_[i].label;
  if (again) {
    ++regrasps_;
    out = PlaceHere(scene, position, yaw);
  }
  regrasping_ = false;
  out.planning_ms = Ms(start);
  return out;
}

execution::Outcome MotionExecutor::PlaceHere(scene::Scene& scene, const Eigen::Vector3d& position,
                                             double yaw) {
  const auto start = Clock::now();
  Adopt(scene);
  if (!scene.held) return {execution::Outcome::Status::kFailed, "the hand is empty", 0.0};
  if (!grasp_) {
    return {execution::Outcome::Status::kFailed,
            "the gripper cannot hold " + scene.held->id + " (no grasp fits it)", 0.0};
  }
  const std::string id = scene.held->id;
  Plan plan = CarryWorld(scene);
  // How far an attempt got: the deepest stage that failed, for the reason.
  std::string reason;
  int depth = -1;
  const auto failed = [&](int level, const std::string& why) {
    if (level > depth) {
      depth = level;
      reason = why;
    }
  };
  bool reachable = false;
  for (double turn : EquivalentYaws(*scene.held, yaw)) {
    std::optional<Release> release = PlanRelease(scene, plan, *grasp_, position, turn, failed);
    if (!release) continue;
    reachable = true;
    const JointPath transit = Transit(plan, q_, release->lower.front());
    if (!transit.solved) {
      failed(3, transit.message);
      continue;
    }
    const Eigen::VectorXd vmax = robot_.max_velocity();
    const Eigen::VectorXd amax = robot_.max_acceleration();
    Record("place " + id + ": transport", TimeParameterize(transit.waypoints, vmax, amax));
    Record("place " + id + ": lower", TimeParameterize(release->lower, vmax, amax));
    RecordGripper("place " + id + ": open the gripper", release->lower.back(),
                  ApproachOpening(*grasp_, robot_.max_opening()));
    Record("place " + id + ": retreat", TimeParameterize(release->retreat, vmax, amax));
    q_ = release->retreat.back();
    grasp_.reset();
    held_id_.clear();
    origin_.reset();
    scene = std::move(release->after);
    return {execution::Outcome::Status::kDone, "", Ms(start)};
  }
  // Held this way the fingers or the hand meet a neighbour there; held another way they would
  // not: put it back, take it that way, and place it.
  if (const std::optional<Grasp> other = RegraspFor(scene, position, yaw)) {
    execution::Outcome regrasped = Regrasp(scene, *other, position, yaw);
    regrasped.planning_ms = Ms(start);
    return regrasped;
  }
  execution::Outcome out;
  out.planning_ms = Ms(start);
  if (!reachable && depth < 0) {
    out.status = execution::Outcome::Status::kUnreachable;
    out.reason = "the place for " + id + " is out of reach";
  } else {
    out.status = execution::Outcome::Status::kNoPath;
    out.reason =
        "no collision-free path to place " + id + (reason.empty() ? "" : " (" + reason + ")");
  }
  return out;
}

// ---- The mobile base ----

bool MotionExecutor::mobile() const {
  return options_.drive && robot_.mount_joints().size() == 4;
}

Stand MotionExecutor::stand() const {
  return robot_.mount().size() == 4 ? Stand::FromMount(robot_.mount()) : Stand{};
}

void MotionExecutor::SetStand(const Stand& stand) const {
  robot_.set_mount(stand.Mount(), robot_.root_pose());
}

// Puts the mount back when a reach check that tried other stands is done.
class MotionExecutor::StandGuard {
 public:
  explicit StandGuard(const MotionExecutor& executor)
      : executor_(executor), saved_(executor.stand()) {}
  ~StandGuard() { executor_.SetStand(saved_); }

 private:
  const MotionExecutor& executor_;
  Stand saved_;
};

void MotionExecutor::Record(std::string label, Trajectory trajectory) {
  Motion motion;
  motion.label = std::move(label);
  const std::size_t n = trajectory.times.size();
  motion.trajectory = std::move(trajectory);
  if (robot_.mount().size() > 0) motion.mount.assign(n, robot_.mount());
  motion.opening.assign(n, opening_);
  motions_.push_back(std::move(motion));
}

void MotionExecutor::RecordGripper(std::string label, const Eigen::VectorXd& q, double opening) {
  Motion motion;
  motion.label = std::move(label);
  motion.kind = "gripper";
  motion.trajectory.times = {0.0, options_.gripper_seconds};
  motion.trajectory.positions = {q, q};
  motion.trajectory.velocities = {Eigen::VectorXd::Zero(q.size()),
                                  Eigen::VectorXd::Zero(q.size())};
  if (robot_.mount().size() > 0) motion.mount.assign(2, robot_.mount());
  motion.opening = {opening_, opening};
  opening_ = opening;
  motions_.push_back(std::move(motion));
}

std::vector<Stand> MotionExecutor::StandsFor(const scene::Scene& scene,
                                             const Eigen::Vector3d& target) const {
  const Stand here = stand();
  std::vector<Stand> stands = StandsAround(scene.table.size, options_.stands);
  OrderForTarget(stands, target, here, scene.table.size, options_.stands);
  std::erase_if(stands, [&](const Stand& s) {
    return std::abs(s.x - here.x) < 1e-6 && std::abs(s.y - here.y) < 1e-6 &&
           std::abs(std::remainder(s.yaw - here.yaw, 2.0 * kPi)) < 1e-6 &&
           std::abs(s.torso - here.torso) < 1e-6;
  });
  // At most stands_checked, and no more than a third of them on one edge of the table: where
  // one side is blocked (a board across the table), the others get their turn.
  std::vector<Stand> out;
  int per_edge[4] = {0, 0, 0, 0};
  const int edge_cap = std::max(1, options_.stands_checked / 3);
  for (const Stand& s : stands) {
    if (static_cast<int>(out.size()) >= options_.stands_checked) break;
    const long turn = std::lround(s.yaw / (0.5 * kPi));
    int& on_edge = per_edge[((turn % 4) + 4) % 4];
    if (on_edge >= edge_cap) continue;
    ++on_edge;
    out.push_back(s);
  }
  return out;
}

bool MotionExecutor::DriveTo(const scene::Scene& scene, const Stand& to, std::string* why) {
  const Stand from = stand();
  // What the arm carries while it tucks and drives.
  Adopt(scene);
  Plan plan = scene.held && grasp_ ? CarryWorld(scene) : Plan(robot_, scene,
                                                               options_.table_thickness);
  plan.opening = opening_;
  const Eigen::VectorXd home = robot_.home();
  JointPath tuck;
  if ((q_ - home).norm() > 1e-9) {
    tuck = Transit(plan, q_, home);
    if (!tuck.solved) {
      if (why) *why = "the arm cannot tuck in to drive (" + tuck.message + ")";
      return false;
    }
  }
  // The drive, every 5 cm and 0.1 rad checked with the arm tucked.
  const std::vector<Eigen::VectorXd> path =
      DrivePath(from, to, scene.table.size, options_.stands);
  {
    StandGuard guard(*this);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Eigen::VectorXd& a = path[i];
      const Eigen::VectorXd& b = path[i + 1];
      const double length = (b.head<2>() - a.head<2>()).norm();
      const int steps = std::max(
          1, static_cast<int>(std::ceil(std::max(length / 0.05, std::abs(b[2] - a[2]) / 0.1))));
      for (int k = 0; k <= steps; ++k) {
        SetStand(Stand::FromMount(a + (b - a) * (static_cast<double>(k) / steps)));
        if (!plan.Valid(home)) {
          if (why) *why = "the way around the table is blocked (" + plan.Blocker(home) + ")";
          return false;
        }
      }
    }
  }
  if (tuck.solved) {
    Record("tuck the arm to drive", TimeParameterize(tuck.waypoints, robot_.max_velocity(),
                                                     robot_.max_acceleration()));
    q_ = home;
  }
  // The drive as a motion of the mount, the arm still.
  Eigen::VectorXd vmax(4), amax(4);
  for (int j = 0; j < 4; ++j) {
    const JointInfo& info = robot_.mount_joints()[static_cast<std::size_t>(j)];
    vmax[j] = info.max_velocity;
    amax[j] = info.max_acceleration;
  }
  const Trajectory drive = TimeParameterize(path, vmax, amax);
  Motion motion;
  char label[96];
  std::snprintf(label, sizeof label, "drive to (%.2f, %.2f)", to.x, to.y);
  motion.label = label;
  motion.kind = "drive";
  motion.trajectory.times = drive.times;
  motion.trajectory.positions.assign(drive.times.size(), q_);
  motion.trajectory.velocities.assign(drive.times.size(), Eigen::VectorXd::Zero(q_.size()));
  motion.mount = drive.positions;
  motion.opening.assign(drive.times.size(), opening_);
  motions_.push_back(std::move(motion));
  SetStand(Stand::FromMount(path.back()));
  ++base_moves_;
  driven_ += DriveLength(from, to, scene.table.size, options_.stands);
  return true;
}

bool MotionExecutor::ReachesFromAnotherStand(const scene::Scene& scene,
                                             const Eigen::Vector3d& target,
                                             const std::function<bool()>& reaches) const {
  if (!mobile()) return false;
  StandGuard guard(*this);
  for (const Stand& s : StandsFor(scene, target)) {
    SetStand(s);
    if (reaches()) return true;
  }
  return false;
}

execution::Outcome MotionExecutor::FromAnotherStand(
    scene::Scene& scene, const Eigen::Vector3d& target, const std::function<bool()>& reaches,
    const std::function<execution::Outcome()>& work, const std::string& what) {
  std::string why;
  int tries = 0;
  const std::vector<Stand> stands = StandsFor(scene, target);
  bool reached = false;
  for (const Stand& s : stands) {
    {
      StandGuard guard(*this);
      SetStand(s);
      if (!reaches()) continue;
    }
    reached = true;
    if (!DriveTo(scene, s, &why)) continue;
    execution::Outcome there = work();
    if (there.ok() || ++tries >= 3 || there.status == execution::Outcome::Status::kFailed) {
      return there;
    }
  }
  if (!reached && !stands.empty()) {
    // No stand will do: say why from the best of them, the arm tucked as it would arrive. The
    // work cannot succeed there (what it checks includes all that `reaches` checks), so it
    // leaves the world and the trajectory as they are; the configuration is put back anyway.
    StandGuard guard(*this);
    const Eigen::VectorXd q = q_;
    SetStand(stands.front());
    q_ = robot_.home();
    regrasping_ = true;  // a regrasp would move things: this only asks why
    const execution::Outcome there = work();
    regrasping_ = false;
    q_ = q;
    if (!there.ok() && there.status != execution::Outcome::Status::kUnreachable &&
        !there.reason.empty()) {
      return {there.status,
              there.reason + ", from the best stand beside the table as from every other", 0.0};
    }
  }
  return {execution::Outcome::Status::kUnreachable,
          what + " is out of reach from every stand beside the table" +
              (why.empty() ? "" : " (" + why + ")"),
          0.0};
}

bool MotionExecutor::CanPick(const scene::Scene& scene, const std::string& id) const {
  if (CanPickHere(scene, id)) return true;
  const scene::Object* object = scene.Find(id);
  return object && ReachesFromAnotherStand(scene, object->position,
                                           [&] { return CanPickHere(scene, id); });
}

bool MotionExecutor::CanPlace(const scene::Scene& scene, const Eigen::Vector3d& position,
                              double yaw) const {
  // As it is held, here or from another stand, before the dearer regrasp anywhere.
  Adopt(scene);
  if (!scene.held || !grasp_) return false;
  const auto as_held = [&] { return ReleasesWith(scene, *grasp_, opening_, position, yaw); };
  const auto regrasped = [&] { return RegraspFor(scene, position, yaw).has_value(); };
  return as_held() || ReachesFromAnotherStand(scene, position, as_held) || regrasped() ||
         ReachesFromAnotherStand(scene, position, regrasped);
}

execution::Outcome MotionExecutor::Pick(scene::Scene& scene, const std::string& id) {
  const auto start = Clock::now();
  const scene::Object* object = scene.Find(id);
  // What no grasp fits is no matter of where the robot stands: say so from here.
  if (!mobile() || !object || scene.held ||
      GraspsFor(*object, robot_.max_opening(), options_.grasps).empty() ||
      CanPickHere(scene, id)) {
    execution::Outcome here = PickHere(scene, id);
    if (here.ok() || !mobile() || !object || here.status == execution::Outcome::Status::kFailed) {
      return here;
    }
  }
  execution::Outcome out = FromAnotherStand(
      scene, object->position, [&] { return CanPickHere(scene, id); },
      [&] { return PickHere(scene, id); }, id);
  out.planning_ms = Ms(start);
  return out;
}

execution::Outcome MotionExecutor::Place(scene::Scene& scene, const Eigen::Vector3d& position,
                                         double yaw) {
  const auto start = Clock::now();
  if (!mobile() || !scene.held || CanPlaceHere(scene, position, yaw)) {
    execution::Outcome here = PlaceHere(scene, position, yaw);
    if (here.ok() || !mobile() || here.status == execution::Outcome::Status::kFailed ||
        !scene.held) {
      return here;
    }
  }
  execution::Outcome out = FromAnotherStand(
      scene, position, [&] { return CanPlaceHere(scene, position, yaw); },
      [&] { return PlaceHere(scene, position, yaw); }, "the place for " + scene.held->id);
  out.planning_ms = Ms(start);
  return out;
}

}  // namespace placewise::arm
