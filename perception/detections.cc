#include <placewise/perception/detections.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include <placewise/scene/catalog.h>
#include <placewise/scene/error.h>
#include <placewise/scene/limits.h>
#include <placewise/scene/names.h>
#include <placewise/scene/scene_io.h>
#include "scene/json_util.h"

namespace placewise::perception {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;
using scene::FormatMetres;
using scene::FormatNumber;
using scene::InputError;

const std::vector<std::string> kFrameKeys = {"frame",       "model_set",  "table_corners",
                                             "camera_pose", "table_size", "detections"};
const std::vector<std::string> kCornerKeys = {"left_back", "right_back", "left_front",
                                              "right_front"};
const std::vector<std::string> kDetectionKeys = {"name", "position", "orientation", "confidence"};

// Corners closer than this are one corner; an edge shorter than this is no edge.
constexpr double kMinCornerDistance = 0.01;
// A corner may be this fraction of the table's mean size off the fitted plane (a hand-measured
// example of a detections file was 2.3 cm off on a 0.9 m table).
constexpr double kPlanarityTolerance = 0.05;
// A rotation matrix this far from orthonormal is not a rotation.
constexpr double kRotationTolerance = 1e-3;
// A quaternion whose length is this far from 1 is not an orientation (rounding is fine).
constexpr double kQuaternionTolerance = 0.05;

std::vector<std::string> ModelSets() {
  std::set<std::string> sets;
  for (const scene::CatalogEntry& e : scene::Catalog::Builtin().entries()) {
    for (const auto& [set, frame] : e.model_frames) sets.insert(set);
  }
  return {sets.begin(), sets.end()};
}

const scene::ModelFrame* ModelFrameOf(const std::string& name, const std::string& set) {
  const scene::CatalogEntry* entry = scene::Catalog::Builtin().Find(name);
  if (!entry) return nullptr;
  const auto frame = entry->model_frames.find(set);
  return frame == entry->model_frames.end() ? nullptr : &frame->second;
}

std::vector<std::string> NamesOf(const std::string& set) {
  std::vector<std::string> names;
  for (const scene::CatalogEntry& e : scene::Catalog::Builtin().entries()) {
    if (e.model_frames.count(set)) names.push_back(e.class_id);
  }
  return names;
}

std::string Join(const std::string& field, const std::string& key) {
  return field.empty() ? key : field + "." + key;
}

const json& Required(const json& object, const std::string& key, const std::string& field,
                     const std::string& expected) {
  if (!object.contains(key))
    throw InputError(Join(field, key), "missing (expected " + expected + ")");
  return object.at(key);
}

TableCorners ParseCorners(const json& value) {
  const std::string field = "table_corners";
  if (!value.is_object())
    throw InputError(field, "expected {\"left_back\": [x, y, z], \"right_back\": ..., ...}");
  scene::CheckKeys(value, field, kCornerKeys);
  auto corner = [&](const std::string& key) {
    return scene::ReadVector<3>(Required(value, key, field, "[x, y, z] in the camera frame"),
                                Join(field, key), "[x, y, z]");
  };
  TableCorners corners;
  corners.left_back = corner("left_back");
  corners.right_back = corner("right_back");
  corners.left_front = corner("left_front");
  corners.right_front = corner("right_front");
  return corners;
}

TableFrame ParseCameraPose(const json& document) {
  const json& pose = Required(document, "camera_pose", "",
                              "the 4 x 4 camera-to-table transform [[r00, r01, r02, tx], ...]");
  if (!pose.is_array() || pose.size() != 4)
    throw InputError("camera_pose", "expected 4 rows of 4 numbers (a 4 x 4 transform)");
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    const Eigen::Vector4d row = scene::ReadVector<4>(
        pose[r], "camera_pose[" + std::to_string(r) + "]", "a row of 4 numbers");
    m.row(r) = row.transpose();
  }
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    throw InputError("camera_pose[3]", "the last row of a rigid transform is [0, 0, 0, 1]");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double off = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > kRotationTolerance || r.determinant() < 0.0) {
    throw InputError("camera_pose",
                     "the upper-left 3 x 3 block is not a rotation (orthonormal, determinant 1)");
  }
  TableFrame frame;
  frame.table_from_camera.linear() = Eigen::Quaterniond(r).normalized().toRotationMatrix();
  frame.table_from_camera.translation() = m.topRightCorner<3, 1>();
  const json& size = Required(document, "table_size", "", "[sx, sy] in metres with camera_pose");
  frame.size = scene::ReadVector<2>(size, "table_size", "[sx, sy]");
  for (int i = 0; i < 2; ++i) {
    if (frame.size[i] <= 0.0) {
      throw InputError("table_size[" + std::to_string(i) + "]",
                       "a table size must be positive, got " + FormatNumber(frame.size[i]));
    }
  }
  return frame;
}

Detection ParseDetection(const json& value, const std::string& field, const std::string& set,
                         const std::vector<std::string>& names) {
  if (!value.is_object())
    throw InputError(field, "expected {\"name\", \"position\", \"orientation\", \"confidence\"}");
  scene::CheckKeys(value, field, kDetectionKeys);
  Detection d;
  const json& name = Required(value, "name", field, "a class of the model set");
  if (!name.is_string()) throw InputError(field + ".name", "expected a class name");
  d.name = name.get<std::string>();
  if (!ModelFrameOf(d.name, set)) {
    throw InputError(field + ".name", "unknown object '" + d.name + "' for model set " + set +
                                          scene::DidYouMean(d.name, names));
  }
  d.position = scene::ReadVector<3>(Required(value, "position", field, "[x, y, z]"),
                                    field + ".position", "[x, y, z]");
  const Eigen::Vector4d q =
      scene::ReadVector<4>(Required(value, "orientation", field, "a quaternion [x, y, z, w]"),
                           field + ".orientation", "a quaternion [x, y, z, w]");
  if (q.norm() < 1e-9) throw InputError(field + ".orientation", "a quaternion of length 0");
  if (std::abs(q.norm() - 1.0) > kQuaternionTolerance) {
    throw InputError(
        field + ".orientation",
        "not a unit quaternion (length " + FormatNumber(q.norm()) + "), expected [x, y, z, w]");
  }
  d.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
  d.confidence = scene::ReadNumber(value, "confidence", field);
  if (d.confidence < 0.0 || d.confidence > 1.0) {
    throw InputError(field + ".confidence",
                     "expected a number in [0, 1], got " + FormatNumber(d.confidence));
  }
  return d;
}

// Twice the signed area of the triangle (a, b, c), seen along the normal n: negative clockwise.
double Turn(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
            const Eigen::Vector3d& n) {
  return (b - a).cross(c - b).dot(n);
}

// One detection in the table frame.
struct Sighting {
  std::string name;
  Eigen::Vector3d center;       // of the model box, table frame
  Eigen::Quaterniond rotation;  // table from model
  Eigen::Vector3d size;         // of the model box
};

// Detections of one object, merged.
struct Cluster {
  std::string name;
  Eigen::Vector3d center_sum = Eigen::Vector3d::Zero();
  Eigen::Vector4d rotation_sum = Eigen::Vector4d::Zero();
  Eigen::Quaterniond first = Eigen::Quaterniond::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  int count = 0;

  Eigen::Vector3d center() const { return center_sum / count; }
  Eigen::Quaterniond rotation() const {
    const Eigen::Vector4d q = rotation_sum.normalized();
    return Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
  }
  void Add(const Sighting& s) {
    if (count == 0) first = s.rotation;
    // q and -q are one rotation: average on first's side.
    const Eigen::Vector4d q = s.rotation.coeffs() * (s.rotation.dot(first) < 0.0 ? -1.0 : 1.0);
    center_sum += s.center;
    rotation_sum += q;
    ++count;
  }
};

// The object a merged detection is: upright with its catalog shape, or lying as its box.
scene::Object ObjectOf(const Cluster& cluster, std::string id, std::vector<std::string>& warnings) {
  const Eigen::Matrix3d r = cluster.rotation().toRotationMatrix();
  int up = 2;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(r(2, i)) > std::abs(r(2, up))) up = i;
  }
  const double sign = r(2, up) < 0.0 ? -1.0 : 1.0;
  // Resting frame: z along the up axis, x and y the next model axes in cyclic order (right-handed
  // with z), y flipped with z when the object is upside down.
  const int ax = (up + 1) % 3;
  const int ay = (up + 2) % 3;
  const Eigen::Vector3d x = r.col(ax);
  const double height = cluster.size[up];
  scene::Object object = scene::MakeObject(std::move(id), cluster.name);
  if (up != 2) {
    scene::SetLying(object, Eigen::Vector3d(cluster.size[ax], cluster.size[ay], height));
  } else if (sign < 0.0) {
    warnings.push_back(object.id + " lies upside down; it keeps its upright footprint");
  }
  const double tilt = std::acos(std::min(1.0, std::abs(r(2, up))));
  if (tilt > 0.35) {
    warnings.push_back(object.id + " is tilted by " + FormatNumber(tilt) +
                       " rad from its nearest resting pose; taken as resting");
  }
  const Eigen::Vector3d c = cluster.center();
  object.position = Eigen::Vector3d(c.x(), c.y(), c.z() - 0.5 * height);
  object.yaw = std::atan2(x.y(), x.x());
  return object;
}

}  // namespace

TableFrame TableFrameFromCorners(const TableCorners& k) {
  const std::string field = "table_corners";
  const std::vector<std::pair<std::string, Eigen::Vector3d>> named = {
      {"left_back", k.left_back},
      {"right_back", k.right_back},
      {"right_front", k.right_front},
      {"left_front", k.left_front}};
  for (const auto& [name, p] : named) {
    if (!p.allFinite()) throw InputError(field + "." + name, "expected finite numbers");
  }
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t j = i + 1; j < 4; ++j) {
      const double d = (named[i].second - named[j].second).norm();
      if (d < kMinCornerDistance) {
        throw InputError(field, named[i].first + " and " + named[j].first + " are " +
                                    FormatMetres(d) +
                                    " apart: four distinct corners make a quadrilateral");
      }
    }
  }
  Eigen::Matrix<double, 3, 4> points;
  for (int i = 0; i < 4; ++i) points.col(i) = named[i].second;
  const Eigen::Vector3d centroid = points.rowwise().mean();
  const Eigen::Matrix<double, 3, 4> centred = points.colwise() - centroid;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(centred * centred.transpose(), Eigen::ComputeFullU);
  Eigen::Vector3d normal = svd.matrixU().col(2);
  const Eigen::Vector2d size(
      0.5 * ((k.left_back - k.left_front).norm() + (k.right_back - k.right_front).norm()),
      0.5 * ((k.left_back - k.right_back).norm() + (k.left_front - k.right_front).norm()));
  // Collinear corners: the second direction of the spread is (nearly) zero.
  const Eigen::Vector3d spread = svd.singularValues().cwiseSqrt();
  if (spread[1] < 1e-3 * spread[0] || spread[1] < kMinCornerDistance) {
    throw InputError(field, "the corners lie on one line: they do not form a quadrilateral");
  }
  const double tolerance = kPlanarityTolerance * size.mean();
  for (int i = 0; i < 4; ++i) {
    const double off = std::abs(centred.col(i).dot(normal));
    if (off > tolerance) {
      throw InputError(field, "the corners are not in one plane: " + named[i].first + " is " +
                                  FormatMetres(off) + " off the plane fitted to them (at most " +
                                  FormatMetres(tolerance) + ")");
    }
  }
  // Towards the camera, which is the origin of the camera frame.
  const double camera_side = (-centroid).dot(normal);
  if (std::abs(camera_side) < 1e-6)
    throw InputError(field, "the camera lies in the table's plane: no side faces it");
  if (camera_side < 0.0) normal = -normal;
  // Seen from the camera (normal up), left_back → right_back → right_front → left_front turns
  // clockwise at every corner.
  int clockwise = 0;
  int counter = 0;
  for (int i = 0; i < 4; ++i) {
    const double turn =
        Turn(points.col(i), points.col((i + 1) % 4), points.col((i + 2) % 4), normal);
    const double scale = (points.col((i + 1) % 4) - points.col(i)).norm() *
                         (points.col((i + 2) % 4) - points.col((i + 1) % 4)).norm();
    if (std::abs(turn) < 1e-3 * scale) {
      throw InputError(field, named[i].first + ", " + named[(i + 1) % 4].first + " and " +
                                  named[(i + 2) % 4].first +
                                  " lie on one line: they do not form a quadrilateral");
    }
    (turn < 0.0 ? clockwise : counter) += 1;
  }
  if (clockwise != 4 && counter != 4) {
    throw InputError(field,
                     "the corners do not form a convex quadrilateral in the order left_back, "
                     "right_back, right_front, left_front (it crosses itself: are two corners "
                     "swapped?)");
  }
  if (counter == 4) {
    throw InputError(field,
                     "left and right are swapped: seen from the camera, the left corners are on "
                     "the right (left / right as the camera sees them)");
  }
  const Eigen::Vector3d front_to_back =
      0.5 * (k.left_back + k.right_back) - 0.5 * (k.left_front + k.right_front);
  const Eigen::Vector3d x = (front_to_back - front_to_back.dot(normal) * normal).normalized();
  const Eigen::Vector3d y = normal.cross(x);
  Eigen::Matrix3d rotation;  // rows: the table axes in the camera frame
  rotation.row(0) = x.transpose();
  rotation.row(1) = y.transpose();
  rotation.row(2) = normal.transpose();
  TableFrame frame;
  frame.table_from_camera.linear() = rotation;
  frame.table_from_camera.translation() = -rotation * centroid;
  frame.size = size;
  return frame;
}

TableFrame TableFrameOf(const DetectionFrame& frame) {
  if (frame.corners.has_value() == frame.camera_pose.has_value())
    throw InputError("table_corners", "give exactly one of \"table_corners\" or \"camera_pose\"");
  return frame.corners ? TableFrameFromCorners(*frame.corners) : *frame.camera_pose;
}

DetectionFrame ParseDetections(std::string_view json_text, const std::string& what) {
  const json document = scene::ParseJsonDocument(json_text, what);
  if (!document.is_object()) {
    throw InputError("", what + " is a JSON object with \"frame\", \"model_set\", " +
                             "\"table_corners\" and \"detections\"");
  }
  scene::CheckKeys(document, "", kFrameKeys);
  const json& frame_name = Required(document, "frame", "", "\"camera\"");
  if (frame_name != "camera")
    throw InputError("frame", "expected \"camera\", got " + scene::EchoJson(frame_name));
  DetectionFrame frame;
  const json& set = Required(document, "model_set", "", "ycb_ichores or ycbv");
  const std::vector<std::string> sets = ModelSets();
  if (!set.is_string() ||
      std::find(sets.begin(), sets.end(), set.get<std::string>()) == sets.end()) {
    const std::string given = set.is_string() ? set.get<std::string>() : set.dump();
    throw InputError("model_set", "unknown model set '" + scene::Printable(given, 40) + "'" +
                                      scene::DidYouMean(given, sets) +
                                      " (known: " + scene::JoinList(sets) + ")");
  }
  frame.model_set = set.get<std::string>();
  const bool corners = document.contains("table_corners");
  const bool pose = document.contains("camera_pose");
  if (corners == pose) {
    throw InputError(corners ? "camera_pose" : "table_corners",
                     "give exactly one of \"table_corners\" (four corners, camera frame) or "
                     "\"camera_pose\" (4 x 4 camera-to-table transform, with \"table_size\")");
  }
  if (corners) {
    if (document.contains("table_size"))
      throw InputError("table_size", "only with \"camera_pose\"; corners give the size");
    frame.corners = ParseCorners(document.at("table_corners"));
    TableFrameFromCorners(*frame.corners);  // checks the quadrilateral
  } else {
    frame.camera_pose = ParseCameraPose(document);
  }
  const json& detections = Required(document, "detections", "", "a list, possibly empty");
  if (!detections.is_array()) throw InputError("detections", "expected a list of detections");
  if (detections.size() > scene::limits::kObjects) {
    throw InputError("detections", "a frame holds at most " +
                                       std::to_string(scene::limits::kObjects) +
                                       " detections, got " + std::to_string(detections.size()));
  }
  const std::vector<std::string> names = NamesOf(frame.model_set);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    frame.detections.push_back(ParseDetection(
        detections[i], "detections[" + std::to_string(i) + "]", frame.model_set, names));
  }
  return frame;
}

DetectionFrame ReadDetectionsFile(const std::string& path) {
  const std::string text = scene::ReadTextFile(path, "detections");
  try {
    return ParseDetections(text, "detections");
  } catch (const InputError& e) {
    throw InputError(e.field(), e.message() + " (in " + scene::Printable(path, 200) + ")");
  }
}

std::string WriteDetections(const DetectionFrame& frame) {
  auto vec = [](const Eigen::Vector3d& v) { return ordered_json{v.x(), v.y(), v.z()}; };
  ordered_json out;
  out["frame"] = "camera";
  out["model_set"] = frame.model_set;
  if (frame.corners) {
    out["table_corners"] = {{"left_back", vec(frame.corners->left_back)},
                            {"right_back", vec(frame.corners->right_back)},
                            {"left_front", vec(frame.corners->left_front)},
                            {"right_front", vec(frame.corners->right_front)}};
  }
  if (frame.camera_pose) {
    const Eigen::Matrix4d m = frame.camera_pose->table_from_camera.matrix();
    ordered_json rows = ordered_json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    out["camera_pose"] = rows;
    out["table_size"] = {frame.camera_pose->size.x(), frame.camera_pose->size.y()};
  }
  ordered_json detections = ordered_json::array();
  for (const Detection& d : frame.detections) {
    const Eigen::Quaterniond& q = d.orientation;
    detections.push_back({{"name", d.name},
                          {"position", vec(d.position)},
                          {"orientation", {q.x(), q.y(), q.z(), q.w()}},
                          {"confidence", d.confidence}});
  }
  out["detections"] = detections;
  return out.dump(2) + "\n";
}

bool DetectionOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!(min_confidence >= 0.0 && min_confidence <= 1.0))
    return fail("min_confidence must be in [0, 1], got " + FormatNumber(min_confidence));
  if (!(merge_distance >= 0.0 && std::isfinite(merge_distance)))
    return fail("merge_distance must be a distance >= 0, got " + FormatNumber(merge_distance));
  if (!(settle.max_snap >= 0.0 && std::isfinite(settle.max_snap)))
    return fail("settle.max_snap must be a distance >= 0, got " + FormatNumber(settle.max_snap));
  return true;
}

ImportedScene SceneFromDetections(std::span<const DetectionFrame> frames,
                                  const DetectionOptions& options, const std::string& description) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("options", error);
  if (frames.empty()) throw InputError("detections", "no detection frame to import");
  ImportedScene imported;
  std::vector<std::string>& warnings = imported.warnings;
  Eigen::Vector2d size_sum = Eigen::Vector2d::Zero();
  std::vector<Cluster> clusters;
  std::vector<std::string> dropped;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const DetectionFrame& frame = frames[f];
    const std::string where = frames.size() > 1 ? "frame " + std::to_string(f + 1) + ": " : "";
    TableFrame table;
    try {
      table = TableFrameOf(frame);
    } catch (const InputError& e) {
      throw InputError(e.field(), where + e.message());
    }
    size_sum += table.size;
    const Eigen::Matrix3d table_rotation = table.table_from_camera.linear();
    for (std::size_t i = 0; i < frame.detections.size(); ++i) {
      const Detection& d = frame.detections[i];
      const scene::ModelFrame* model = ModelFrameOf(d.name, frame.model_set);
      if (!model) {
        throw InputError(
            "detections[" + std::to_string(i) + "].name",
            where + "unknown object '" + d.name + "' for model set " + frame.model_set);
      }
      if (d.confidence < options.min_confidence) {
        dropped.push_back(d.name + " (" + FormatNumber(d.confidence) + ")");
        continue;
      }
      Sighting s;
      s.name = d.name;
      s.rotation = Eigen::Quaterniond(table_rotation * d.orientation.toRotationMatrix());
      s.center =
          table.table_from_camera * d.position + s.rotation * (model->bbox_min + 0.5 * model->size);
      s.size = model->size;
      Cluster* match = nullptr;
      double best = options.merge_distance;
      for (Cluster& c : clusters) {
        const double distance = (c.center() - s.center).norm();
        if (c.name == s.name && distance <= best) best = distance, match = &c;
      }
      if (!match) {
        Cluster cluster;
        cluster.name = s.name;
        cluster.size = s.size;
        clusters.push_back(std::move(cluster));
        match = &clusters.back();
      }
      match->Add(s);
    }
  }
  if (!dropped.empty()) {
    warnings.push_back("dropped " + std::to_string(dropped.size()) + " detection" +
                       (dropped.size() == 1 ? "" : "s") + " below confidence " +
                       FormatNumber(options.min_confidence) + ": " + scene::JoinList(dropped, 8));
  }
  scene::Scene& out = imported.scene;
  out.table.size = size_sum / static_cast<double>(frames.size());
  out.imported_from = description;
  std::map<std::string, int> seen;
  for (const Cluster& cluster : clusters) {
    const int n = ++seen[cluster.name];
    std::string id = n == 1 ? cluster.name : cluster.name + "_" + std::to_string(n);
    scene::Object object = ObjectOf(cluster, std::move(id), warnings);
    const Eigen::Vector2d centre = object.FootprintCentroid();
    if (out.table.InsideMargin({centre}) < 0.0) {
      warnings.push_back(object.id + " at (" + FormatNumber(centre.x()) + ", " +
                         FormatNumber(centre.y()) + ") is off the table: dropped");
      continue;
    }
    out.objects.push_back(std::move(object));
  }
  const std::vector<std::string> settled = Settle(out, options.settle);
  warnings.insert(warnings.end(), settled.begin(), settled.end());
  // What Settle leaves must load as an imported scene (throws for what it cannot keep).
  (void)scene::ValidateScene(out);
  return imported;
}

DetectionSource::DetectionSource(std::vector<std::string> paths, DetectionOptions options)
    : paths_(std::move(paths)), options_(std::move(options)) {
  description_ = "detections " + scene::JoinList(paths_);
  if (paths_.size() > 1) description_ += " (" + std::to_string(paths_.size()) + " frames)";
}

DetectionSource::DetectionSource(std::vector<DetectionFrame> frames, std::string description,
                                 DetectionOptions options)
    : frames_(std::move(frames)),
      description_(std::move(description)),
      options_(std::move(options)) {}

std::string DetectionSource::Describe() const { return description_; }

ImportedScene DetectionSource::DoLoad() const {
  if (paths_.empty()) return SceneFromDetections(frames_, options_, description_);
  std::vector<DetectionFrame> frames;
  for (const std::string& path : paths_) frames.push_back(ReadDetectionsFile(path));
  try {
    return SceneFromDetections(frames, options_, description_);
  } catch (const InputError& e) {
    throw InputError(e.field(), e.message() + " (importing " + description_ + ")");
  }
}

}  // namespace placewise::perception
