// Camera-frame detections — what a pose estimator such as YOLOX + GDR-Net reports — turned into a
// table-frame scene (docs/detections.md).
//
//   DetectionFrame frame = ReadDetectionsFile("D.json");         // strict: throws InputError
//   ImportedScene imported = SceneFromDetections({&frame, 1});   // table frame, settled
//
//   DetectionSource source({"D1.json", "D2.json"});             // several frames, merged
//   ImportedScene merged = source.Load();
//
// The file:
//   { "frame": "camera", "model_set": "ycb_ichores",
//     "table_corners": {"left_back": [x, y, z], "right_back": ..., "left_front": ...,
//                       "right_front": ...},
//     "detections": [{"name": "029_plate", "position": [x, y, z],
//                     "orientation": [qx, qy, qz, qw], "confidence": 0.94}] }
// Instead of "table_corners" a file may give the camera's pose: "camera_pose", the 4 × 4
// camera-to-table transform (row-major, [[r00, r01, r02, tx], ..., [0, 0, 0, 1]]: a camera-frame
// point p maps to R p + t in the table frame), with "table_size": [sx, sy].
//
// Table frame from the corners (left / right as the camera sees them): z = the normal of the
// plane fitted to the corners, towards the camera; x = from the midpoint of the front edge
// towards the midpoint of the back edge, projected into the plane; y = z × x; origin = the
// corners' centroid; size = the mean lengths of opposite edges.
//
// Each object: its model box (bbox_min, size of the frame's model set) under the detected
// rotation. The model axis nearest the table's up direction becomes the object's up: along the
// model's z the object stands (or lies upside down) and keeps its catalog shape; along x or y it
// lies on its side and becomes the box it presents (scene::SetLying), keeping its class. Its
// position is the bottom centre of that box, its yaw the turn of the box's x about the table's z.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <placewise/perception/scene_source.h>
#include <placewise/perception/settle.h>

namespace placewise::perception {

struct Detection {
  std::string name;  // a class of the model set: "029_plate"
  // The model origin and the model frame's rotation, camera frame.
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  double confidence = 1.0;
};

// The table top's corners in the camera frame, left and right as the camera sees them.
struct TableCorners {
  Eigen::Vector3d left_back = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_back = Eigen::Vector3d::Zero();
  Eigen::Vector3d left_front = Eigen::Vector3d::Zero();
  Eigen::Vector3d right_front = Eigen::Vector3d::Zero();
};

// Where the table is, seen from one camera.
struct TableFrame {
  Eigen::Isometry3d table_from_camera = Eigen::Isometry3d::Identity();
  Eigen::Vector2d size{0.9, 0.6};
};

// One detection file: one image's detections and where its table is.
struct DetectionFrame {
  std::string model_set = "ycb_ichores";
  // Exactly one of the two: the corners, or the camera pose (with table_size).
  std::optional<TableCorners> corners;
  std::optional<TableFrame> camera_pose;
  std::vector<Detection> detections;
};

// Parses and checks one document: every field present and of its type, no unknown field, a known
// model set, names of that set, finite numbers, non-zero quaternions, confidences in [0, 1],
// corners forming a planar, convex quadrilateral (or a rigid camera pose). Throws
// scene::InputError naming the field ("detections[2].orientation: ..."); `what` names the
// document in messages.
DetectionFrame ParseDetections(std::string_view json_text, const std::string& what = "detections");
DetectionFrame ReadDetectionsFile(const std::string& path);
// The JSON of ParseDetections (quaternions as [x, y, z, w]); parses back to the same frame.
std::string WriteDetections(const DetectionFrame& frame);

// The table frame of docs/detections.md from four corners. Throws scene::InputError ("table_corners")
// for corners that do not form a quadrilateral: duplicate, collinear, not in one plane (a corner
// farther than 5 % of the table's mean size from the fitted plane), self-intersecting or mirrored
// (left and right swapped), or a plane through the camera.
TableFrame TableFrameFromCorners(const TableCorners& corners);
TableFrame TableFrameOf(const DetectionFrame& frame);

struct DetectionOptions {
  // Detections below this confidence are dropped (and named in a warning).
  double min_confidence = 0.5;
  // Detections of one class whose box centres are closer than this (metres) are one object,
  // across frames and within one: the union of what was seen, poses averaged.
  double merge_distance = 0.03;
  SettleOptions settle;

  bool IsValid(std::string* error) const;
};

// The settled table-frame scene of one or more frames of the same table (the table size is the
// frames' mean). Objects are named by class, a second one of a class "<class>_2" and so on; an
// object whose centre is off the table is dropped with a warning. Throws scene::InputError for
// invalid options or a frame that is not valid (see ParseDetections), and from Settle.
ImportedScene SceneFromDetections(std::span<const DetectionFrame> frames,
                                  const DetectionOptions& options = {},
                                  const std::string& description = "detections");

// Detection files, or frames already parsed, as a scene source.
class DetectionSource : public SceneSource {
 public:
  explicit DetectionSource(std::vector<std::string> paths, DetectionOptions options = {});
  DetectionSource(std::vector<DetectionFrame> frames, std::string description,
                  DetectionOptions options = {});

  std::string Describe() const override;

 protected:
  ImportedScene DoLoad() const override;

 private:
  std::vector<std::string> paths_;
  std::vector<DetectionFrame> frames_;
  std::string description_;
  DetectionOptions options_;
};

}  // namespace placewise::perception
