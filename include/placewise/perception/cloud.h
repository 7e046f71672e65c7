// Point clouds → scenes: a PCD or PLY file (or a cloud in memory) of a table with objects on it
// becomes a table-frame scene of catalog objects.
//
//   CloudSource source("table.pcd");                 // or CloudSource(PointCloud{...})
//   ImportedScene imported = source.Load();          // throws scene::InputError
//
//   CloudScene analysed = AnalyseCloud(cloud);       // the same, with what each cluster measured
//   for (const ClusterReport& c : analysed.clusters) std::cout << c.id << " " << c.score << "\n";
//
// The pipeline (PCL): drop NaN / infinite points → voxel grid → the table plane by RANSAC → the
// table frame → points above the plane → Euclidean clusters (a sparse strip, a face seen at a
// grazing angle, joins the cluster whose footprint it touches) → a cluster with a flat top and
// something smaller standing on it is split there → per cluster the footprint (CGAL hull of the
// points projected on the plane), height and mean colour → the catalog class whose box and
// colour fit best, with a score; below `min_score` a custom object `unknown_N` (a box of the
// footprint's smallest bounding rectangle, or a cylinder when the footprint is round). A catalog
// object's pose is then refined by fitting its primitive's surface to the cluster's points (x, y,
// yaw; Gauss–Newton), since a camera sees only the near side of round objects. Objects on a
// support rest at its model top.
//
// Table frame from the plane (the table frame of docs/scene-format.md, as a camera on the robot's side sees it): z = the
// plane's normal, towards the sensor; x = along the longer side of the smallest rectangle around
// the plane's points (their hull), pointing away from the sensor (the sensor is on the −x side);
// y = z × x; origin = the rectangle's centre; table size = its sides. With a known
// `cloud_to_table` pose that frame is used as given and the table's size is twice the plane
// points' largest |x| and |y|.
//
// Limits: objects closer than `cluster_tolerance` are one cluster; an object as large as its
// support, or wider, is not split off it; contents of a container are not told from it; without
// colours, classes of one size and shape (apple, orange) cannot be told apart.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include <placewise/perception/camera.h>
#include <placewise/perception/scene_source.h>
#include <placewise/scene/catalog.h>

namespace placewise::perception {

struct CloudOptions {
  double voxel_leaf = 0.005;         // metres; 0 = no voxel filter
  double plane_distance = 0.006;     // RANSAC inlier distance to the table plane
  int plane_iterations = 1000;       // RANSAC iterations at most
  int min_plane_points = 500;        // after the voxel filter; fewer = no table found
  double min_height = 0.008;         // points higher above the plane than this are objects
  double max_height = 0.6;           // and lower than this (lamps, arms, walls are not)
  double cluster_tolerance = 0.015;  // Euclidean clustering distance
  int min_cluster_points = 15;       // smaller clusters are noise
  int max_cluster_points = 500000;
  // Below this score (0–1) a cluster is `unknown_N` instead of a catalog class.
  double min_score = 0.2;
  // Fit the class's primitive to the points for the position and yaw.
  bool refine_pose = true;
  // The cloud-to-table transform, when it is known (a calibrated camera): skips the frame fit.
  std::optional<Eigen::Isometry3d> cloud_to_table;
  const scene::Catalog* catalog = &scene::Catalog::Builtin();

  // Throws scene::InputError naming the field.
  void Validate() const;
};

// What one cluster measured and what it was taken for.
struct ClusterReport {
  std::string id;        // of the object made from it
  std::string class_id;  // a catalog class, or "custom" for unknown_N
  double score = 0.0;    // of class_id; for unknown_N, of best_class
  std::string best_class;
  int points = 0;
  Eigen::Vector2d extent =
      Eigen::Vector2d::Zero();  // sides of the footprint's rectangle, long first
  double height = 0.0;
  std::optional<Eigen::Vector3i> rgb;  // mean colour, when the cloud has colours
};

struct [[nodiscard]] CloudScene {
  ImportedScene imported;
  std::vector<ClusterReport> clusters;
  Eigen::Isometry3d cloud_to_table = Eigen::Isometry3d::Identity();
  int dropped_points = 0;  // NaN or infinite
  int plane_points = 0;    // after the voxel filter
};

// Throws scene::InputError: an empty cloud, every point NaN, no plane with enough points.
CloudScene AnalyseCloud(const PointCloud& cloud, const CloudOptions& options = {},
                        const std::string& source = "cloud");

// PCD (ASCII or binary) or PLY, by the extension; with colours when the file has them ("rgb" or
// "rgba" fields; PLY red/green/blue). Throws scene::InputError naming the file when it is missing,
// of another type, or unreadable.
PointCloud ReadPointCloud(const std::string& path);
// Binary PCD or PLY, by the extension, with colours when the cloud has them and the sensor origin.
void WritePointCloud(const PointCloud& cloud, const std::string& path);

class CloudSource : public SceneSource {
 public:
  explicit CloudSource(std::string path, CloudOptions options = {});
  explicit CloudSource(PointCloud cloud, CloudOptions options = {});

  std::string Describe() const override;

 protected:
  ImportedScene DoLoad() const override;

 private:
  std::string path_;
  std::optional<PointCloud> cloud_;
  CloudOptions options_;
};

}  // namespace placewise::perception
