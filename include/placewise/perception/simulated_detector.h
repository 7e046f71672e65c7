// A simulated pose estimator: from a ground-truth scene, the camera-frame detections a real one
// would report (docs/detections.md), with Gaussian pose noise, missed objects and false
// positives, all drawn from one seeded generator (the same seed gives the same detections).
// The evaluation uses it to show that placement variance comes from pose noise.
//
//   SimulatedDetectorOptions options;
//   options.position_noise = 0.01;                       // σ, metres, along table x and y
//   options.seed = 7;
//   SimulatedSource source(truth, options);              // truth → detections → scene
//   ImportedScene perceived = source.Load();
//
// The camera: by default a head camera above the robot's edge of the table (−x), 0.3 m beyond
// it and as high as it is far from the table's centre, looking at the centre (45° down), image
// x to the right (−y of the table), y down. The table corners it reports are the true ones.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <placewise/perception/detections.h>
#include <placewise/perception/scene_source.h>

namespace placewise::perception {

struct SimulatedDetectorOptions {
  // Standard deviations of the noise added to every true detection, in the table frame:
  // position along x and y, height along z (metres), yaw about z (radians).
  double position_noise = 0.0;
  double height_noise = 0.0;
  double yaw_noise = 0.0;
  // The chance that an object is not detected in a frame.
  double miss_rate = 0.0;
  // False detections per true object and frame (each true object adds one with this chance):
  // a random class of the model set, upright, somewhere on the table.
  double false_positive_rate = 0.0;
  // The confidence reported for every detection, true or false.
  double confidence = 0.9;
  // Independent frames (images); DetectionSource merges them.
  int frames = 1;
  std::uint64_t seed = 1;
  std::string model_set = "ycb_ichores";
  // The camera's pose in the table frame (camera-to-table); empty: the head camera above.
  std::optional<Eigen::Isometry3d> table_from_camera;

  bool IsValid(std::string* error) const;
};

// The head camera of the header comment for a table of `table_size`.
Eigen::Isometry3d DefaultCameraPose(const Eigen::Vector2d& table_size);

struct [[nodiscard]] SimulatedDetections {
  std::vector<DetectionFrame> frames;
  // Objects a detector cannot report: custom shapes, classes without a model in the set.
  std::vector<std::string> warnings;
};

// Throws scene::InputError for invalid options.
SimulatedDetections SimulateDetections(const scene::Scene& truth,
                                       const SimulatedDetectorOptions& options);

// The camera-frame detection of one object of a scene with no noise (its model origin and
// rotation): the inverse of what SceneFromDetections does with a detection. Objects lying on
// their side (scene::SetLying) are laid with the model axis their box's height matches up.
Detection DetectionOf(const scene::Object& object, const std::string& model_set,
                      const Eigen::Isometry3d& table_from_camera);

// truth → SimulateDetections → SceneFromDetections. An object seen keeps the id of the true
// object it came from (the nearest of its class within 5 σ + the merge distance); false
// positives are named by class. The held object is carried over (a hand knows what it holds).
class SimulatedSource : public SceneSource {
 public:
  SimulatedSource(scene::Scene truth, SimulatedDetectorOptions options,
                  DetectionOptions detection = {});

  std::string Describe() const override;

 protected:
  ImportedScene DoLoad() const override;

 private:
  scene::Scene truth_;
  SimulatedDetectorOptions options_;
  DetectionOptions detection_;
};

}  // namespace placewise::perception
