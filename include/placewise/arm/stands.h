// Where a mobile robot stands to work at the table: stands around the table's edges, off its top
// and facing it, the order in which to try them for a target, and the drive from one to another
// around the table.
//
//   StandOptions options;                                      // table 0.75 m high, ...
//   Stand here = DefaultStand(table_size, options);            // middle of the -x edge
//   std::vector<Stand> stands = StandsAround(table_size, options);
//   OrderForTarget(stands, target, here, table_size, options); // most promising first
//   std::vector<Eigen::VectorXd> path = DrivePath(here, stands[0], table_size, options);
//
// A stand is the mount of RobotModel::MobilePanda (or any robot whose mount joints are x, y,
// yaw and a torso lift): the base's centre on the floor, its heading, the lift.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace placewise::arm {

struct Stand {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;    // the base's heading, radians (0: facing +x)
  double torso = 0.0;  // the lift, metres

  Eigen::VectorXd Mount() const;  // {x, y, yaw, torso}
  static Stand FromMount(const Eigen::VectorXd& mount);
};

struct StandOptions {
  double table_height = 0.75;  // the floor lies this far below the table top
  // From the table's edge to the base's centre: the base's radius (0.27 m) and 3 cm.
  double standoff = 0.30;
  double along_step = 0.10;  // spacing of stands along an edge
  std::vector<double> torso_levels = {0.0, 0.15, 0.30};
  // How far the arm's base (panda_link0) stands in front of the base's centre.
  double arm_forward = 0.20;
  // The horizontal distance from the arm's base to a target that the arm reaches best, and the
  // farthest worth trying.
  double comfortable_reach = 0.45;
  double max_reach = 0.82;
  // Metres of driving worth one metre of reach comfort when ordering stands.
  double drive_weight = 0.5;
};

// The URDF root's pose for a mobile robot: the floor, `table_height` below the table frame.
Eigen::Isometry3d FloorPose(const StandOptions& options);

// Facing the table from the middle of its -x edge (the robot's side), torso down.
Stand DefaultStand(const Eigen::Vector2d& table_size, const StandOptions& options);

// Every stand around a table of `table_size` (x, y extents): along each edge every along_step
// (within the edge's length), `standoff` outside it, facing the table, at each torso level.
std::vector<Stand> StandsAround(const Eigen::Vector2d& table_size, const StandOptions& options);

// Where the arm's base stands (table frame, x and y) for a stand.
Eigen::Vector2d ArmBaseOf(const Stand& stand, const StandOptions& options);

// How far the base drives from `a` to `b` around the table (along the rectangle `standoff`
// outside its edges, the shorter way).
double DriveLength(const Stand& a, const Stand& b, const Eigen::Vector2d& table_size,
                   const StandOptions& options);

// Sorts `stands` for reaching `target` (table frame) from `current`: stands whose arm base is
// out of max_reach of the target are dropped; the rest ordered by how far the target is from a
// comfortable reach, plus the drive (drive_weight per metre), lower torso first on ties.
void OrderForTarget(std::vector<Stand>& stands, const Eigen::Vector3d& target,
                    const Stand& current, const Eigen::Vector2d& table_size,
                    const StandOptions& options);

// The mount's waypoints from `a` to `b`: lift changes at `a`, along the rectangle `standoff`
// outside the table's edges (turning at its corners to face the next edge), the shorter way.
// Never crosses the table. Starts with a's mount and ends with b's.
std::vector<Eigen::VectorXd> DrivePath(const Stand& a, const Stand& b,
                                       const Eigen::Vector2d& table_size,
                                       const StandOptions& options);

}  // namespace placewise::arm
