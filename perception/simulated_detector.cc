#include <placewise/perception/simulated_detector.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <placewise/scene/catalog.h>
#include <placewise/scene/error.h>
#include "scene/json_util.h"

namespace placewise::perception {
namespace {

using scene::FormatNumber;

const scene::ModelFrame* ModelFrameOf(const std::string& class_id, const std::string& set) {
  const scene::CatalogEntry* entry = scene::Catalog::Builtin().Find(class_id);
  if (!entry) return nullptr;
  const auto frame = entry->model_frames.find(set);
  return frame == entry->model_frames.end() ? nullptr : &frame->second;
}

// The model axis that points up for `object`: z when it stands, else the axis whose resting box
// (the next two axes in cyclic order, then this one) matches its shape best.
int UpAxis(const scene::Object& object, const Eigen::Vector3d& model_size) {
  if (!object.lying) return 2;
  int best = 0;
  double best_error = std::numeric_limits<double>::infinity();
  for (int up = 0; up < 3; ++up) {
    const Eigen::Vector3d box(model_size[(up + 1) % 3], model_size[(up + 2) % 3], model_size[up]);
    const double error = (box - object.shape.size).norm();
    if (error < best_error) best_error = error, best = up;
  }
  return best;
}

// The object's model rotation and model-box centre in the table frame.
std::pair<Eigen::Matrix3d, Eigen::Vector3d> TablePose(const scene::Object& object,
                                                      const scene::ModelFrame& model) {
  const int up = UpAxis(object, model.size);
  Eigen::Matrix3d resting_from_model = Eigen::Matrix3d::Zero();
  resting_from_model(0, (up + 1) % 3) = 1.0;
  resting_from_model(1, (up + 2) % 3) = 1.0;
  resting_from_model(2, up) = 1.0;
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(object.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
      resting_from_model;
  const Eigen::Vector3d center = object.position + Eigen::Vector3d(0, 0, 0.5 * model.size[up]);
  return {rotation, center};
}

Detection DetectionAt(const std::string& name, const Eigen::Matrix3d& rotation,
                      const Eigen::Vector3d& center, const scene::ModelFrame& model,
                      const Eigen::Isometry3d& camera_from_table, double confidence) {
  Detection d;
  d.name = name;
  const Eigen::Vector3d origin = center - rotation * (model.bbox_min + 0.5 * model.size);
  d.position = camera_from_table * origin;
  d.orientation = Eigen::Quaterniond(camera_from_table.linear() * rotation).normalized();
  d.confidence = confidence;
  return d;
}

}  // namespace

bool SimulatedDetectorOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  auto sigma = [](double s) { return std::isfinite(s) && s >= 0.0; };
  auto probability = [](double p) { return p >= 0.0 && p <= 1.0; };
  if (!sigma(position_noise))
    return fail("position_noise must be a standard deviation >= 0, got " +
                FormatNumber(position_noise));
  if (!sigma(height_noise))
    return fail("height_noise must be a standard deviation >= 0, got " +
                FormatNumber(height_noise));
  if (!sigma(yaw_noise))
    return fail("yaw_noise must be a standard deviation >= 0, got " + FormatNumber(yaw_noise));
  if (!probability(miss_rate))
    return fail("miss_rate must be in [0, 1], got " + FormatNumber(miss_rate));
  if (!probability(false_positive_rate))
    return fail("false_positive_rate must be in [0, 1], got " + FormatNumber(false_positive_rate));
  if (!probability(confidence))
    return fail("confidence must be in [0, 1], got " + FormatNumber(confidence));
  if (frames < 1) return fail("frames must be at least 1, got " + std::to_string(frames));
  if (model_set != "ycb_ichores" && model_set != "ycbv")
    return fail("unknown model_set '" + model_set + "' (ycb_ichores or ycbv)");
  if (table_from_camera && !table_from_camera->matrix().allFinite())
    return fail("table_from_camera must be finite");
  return true;
}

Eigen::Isometry3d DefaultCameraPose(const Eigen::Vector2d& table_size) {
  const double back = 0.5 * table_size.x() + 0.3;
  const Eigen::Vector3d eye(-back, 0.0, back);
  const Eigen::Vector3d forward = (-eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d down = forward.cross(right);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = right;
  pose.linear().col(1) = down;
  pose.linear().col(2) = forward;
  pose.translation() = eye;
  return pose;
}

Detection DetectionOf(const scene::Object& object, const std::string& model_set,
                      const Eigen::Isometry3d& table_from_camera) {
  const scene::ModelFrame* model = ModelFrameOf(object.class_id, model_set);
  if (!model) {
    throw scene::InputError(object.id, "a detector of the " + model_set + " models cannot see " +
                                           object.id + " (class " + object.class_id + ")");
  }
  const auto [rotation, center] = TablePose(object, *model);
  return DetectionAt(object.class_id, rotation, center, *model, table_from_camera.inverse(), 1.0);
}

SimulatedDetections SimulateDetections(const scene::Scene& truth,
                                       const SimulatedDetectorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw scene::InputError("perception", error);
  SimulatedDetections out;
  const Eigen::Isometry3d table_from_camera =
      options.table_from_camera.value_or(DefaultCameraPose(truth.table.size));
  const Eigen::Isometry3d camera_from_table = table_from_camera.inverse();
  TableCorners corners;
  const Eigen::Vector2d half = 0.5 * truth.table.size;
  corners.left_back = camera_from_table * Eigen::Vector3d(half.x(), half.y(), 0);
  corners.right_back = camera_from_table * Eigen::Vector3d(half.x(), -half.y(), 0);
  corners.left_front = camera_from_table * Eigen::Vector3d(-half.x(), half.y(), 0);
  corners.right_front = camera_from_table * Eigen::Vector3d(-half.x(), -half.y(), 0);

  std::vector<const scene::Object*> visible;
  for (const scene::Object& object : truth.objects) {
    if (ModelFrameOf(object.class_id, options.model_set)) {
      visible.push_back(&object);
    } else {
      out.warnings.push_back(object.id + " (class " + object.class_id + ") has no model in the " +
                             options.model_set + " set: a detector cannot report it");
    }
  }
  std::vector<std::string> classes;
  for (const scene::CatalogEntry& e : scene::Catalog::Builtin().entries()) {
    if (e.model_frames.count(options.model_set)) classes.push_back(e.class_id);
  }

  std::mt19937_64 random(options.seed);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int f = 0; f < options.frames; ++f) {
    DetectionFrame frame;
    frame.model_set = options.model_set;
    frame.corners = corners;
    for (const scene::Object* object : visible) {
      // Every draw happens whether or not it is used, so one option does not shift the others.
      const double missed = uniform(random);
      const Eigen::Vector3d noise(options.position_noise * unit_normal(random),
                                  options.position_noise * unit_normal(random),
                                  options.height_noise * unit_normal(random));
      const double turn = options.yaw_noise * unit_normal(random);
      if (missed >= options.miss_rate) {
        const scene::ModelFrame& model = *ModelFrameOf(object->class_id, options.model_set);
        const auto [rotation, center] = TablePose(*object, model);
        const Eigen::Matrix3d turned =
            Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * rotation;
        frame.detections.push_back(DetectionAt(object->class_id, turned, center + noise, model,
                                               camera_from_table, options.confidence));
      }
      const double false_positive = uniform(random);
      const std::size_t pick =
          std::min(classes.size() - 1, static_cast<std::size_t>(uniform(random) * classes.size()));
      const Eigen::Vector2d where((uniform(random) - 0.5) * (truth.table.size.x() - 0.1),
                                  (uniform(random) - 0.5) * (truth.table.size.y() - 0.1));
      const double yaw = (2.0 * uniform(random) - 1.0) * M_PI;
      if (false_positive < options.false_positive_rate) {
        const scene::ModelFrame& model = *ModelFrameOf(classes[pick], options.model_set);
        const Eigen::Matrix3d rotation =
            Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d center(where.x(), where.y(), 0.5 * model.size.z());
        frame.detections.push_back(DetectionAt(classes[pick], rotation, center, model,
                                               camera_from_table, options.confidence));
      }
    }
    out.frames.push_back(std::move(frame));
  }
  return out;
}

SimulatedSource::SimulatedSource(scene::Scene truth, SimulatedDetectorOptions options,
                                 DetectionOptions detection)
    : truth_(std::move(truth)), options_(std::move(options)), detection_(std::move(detection)) {}

std::string SimulatedSource::Describe() const {
  return "simulated detector (position noise " + FormatNumber(options_.position_noise) +
         " m, yaw noise " + FormatNumber(options_.yaw_noise) + " rad, miss rate " +
         FormatNumber(options_.miss_rate) + ", false positives " +
         FormatNumber(options_.false_positive_rate) + ", seed " + std::to_string(options_.seed) +
         ")";
}

ImportedScene SimulatedSource::DoLoad() const {
  SimulatedDetections detections = SimulateDetections(truth_, options_);
  ImportedScene imported = SceneFromDetections(detections.frames, detection_, Describe());
  imported.warnings.insert(imported.warnings.begin(), detections.warnings.begin(),
                           detections.warnings.end());
  scene::Scene& seen = imported.scene;
  // The simulation knows which true object each detection came from: the nearest one of its
  // class, each taken once, lends its id, so that commands naming the truth's ids still work.
  // False positives keep their class names, made unique.
  std::vector<bool> taken(truth_.objects.size(), false);
  std::vector<std::string> ids(seen.objects.size());
  for (std::size_t i = 0; i < seen.objects.size(); ++i) {
    const scene::Object& o = seen.objects[i];
    double best = std::numeric_limits<double>::infinity();
    std::size_t match = truth_.objects.size();
    for (std::size_t t = 0; t < truth_.objects.size(); ++t) {
      const scene::Object& want = truth_.objects[t];
      const double d = (want.FootprintCentroid() - o.FootprintCentroid()).norm();
      if (!taken[t] && want.class_id == o.class_id && d < best) best = d, match = t;
    }
    // Farther than this from every true object of its class, a detection is a false positive.
    const double reach = 5.0 * options_.position_noise + detection_.merge_distance;
    if (match < truth_.objects.size() && best <= reach) {
      taken[match] = true;
      ids[i] = truth_.objects[match].id;
    }
  }
  for (std::size_t i = 0; i < seen.objects.size(); ++i) {
    if (!ids[i].empty()) continue;
    const std::string& base = seen.objects[i].class_id;
    std::string id = base;
    for (int n = 2; std::find(ids.begin(), ids.end(), id) != ids.end(); ++n)
      id = base + "_" + std::to_string(n);
    ids[i] = id;
  }
  for (std::size_t i = 0; i < seen.objects.size(); ++i) seen.objects[i].id = ids[i];
  // What the hand holds is known, not seen.
  seen.held = truth_.held;
  seen.meshes = truth_.meshes;
  return imported;
}

}  // namespace placewise::perception
