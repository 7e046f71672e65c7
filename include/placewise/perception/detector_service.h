// A client for an external detector + pose-estimator server (YOLOX + GDR-Net behind HTTP): it
// POSTs an image and the camera intrinsics as JSON and reads back detections in the format of
// perception/detections.h.
//
//   DetectorRequest request;
//   request.rgb_png = ReadBytes("rgb.png");             // encoded PNG bytes
//   request.intrinsics = {615.0, 615.0, 320.0, 240.0, 640, 480};
//   DetectorServiceOptions options;
//   options.url = "http://localhost:8000/detect";
//   DetectorServiceSource source(request, options);
//   ImportedScene imported = source.Load();              // throws DetectorServiceError
//
// Request body:
//   {"rgb_png": "<base64>", "intrinsics": {"fx", "fy", "cx", "cy", "width", "height"},
//    "depth_png": "<base64 of a 16-bit PNG>", "depth_scale": 0.001}   (depth optional; metres
//                                                                      per depth unit)
// Response body: one detections document (ParseDetections). A status >= 400 is an error whose
// message the server may give as {"error": "..."} or {"error": {"message": "..."}}.
#pragma once

#include <string>

#include <placewise/perception/detections.h>
#include <placewise/perception/scene_source.h>

namespace placewise::perception {

struct CameraIntrinsics {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  int width = 0;
  int height = 0;
};

struct DetectorRequest {
  std::string rgb_png;    // encoded PNG bytes (not base64)
  std::string depth_png;  // encoded 16-bit PNG bytes, or empty for none
  double depth_scale = 0.001;
  CameraIntrinsics intrinsics;
};

struct DetectorServiceOptions {
  std::string url;  // the endpoint, e.g. "http://localhost:8000/detect"
  double connect_timeout_s = 5.0;
  double timeout_s = 30.0;  // the whole request, answer included

  bool IsValid(std::string* error) const;
};

// The server could not be reached, did not answer in time, answered with an error status or
// with something that is not a detections document. The message names the URL and the problem.
class DetectorServiceError : public std::runtime_error {
 public:
  enum class Kind { kConnection, kTimeout, kStatus, kMalformed };
  DetectorServiceError(Kind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

// The request body of the header comment. Throws scene::InputError for a request without an
// image or with intrinsics that are not positive.
std::string DetectorRequestJson(const DetectorRequest& request);

// One round trip. Throws scene::InputError for invalid options or request, DetectorServiceError
// for everything the server does wrong.
DetectionFrame RequestDetections(const DetectorRequest& request,
                                 const DetectorServiceOptions& options);

// The detections of one request, as a scene (DetectionSource's merging and settling).
class DetectorServiceSource : public SceneSource {
 public:
  DetectorServiceSource(DetectorRequest request, DetectorServiceOptions options,
                        DetectionOptions detection = {});

  std::string Describe() const override;

 protected:
  ImportedScene DoLoad() const override;

 private:
  DetectorRequest request_;
  DetectorServiceOptions options_;
  DetectionOptions detection_;
};

// Standard base64 (RFC 4648, with padding).
std::string Base64Encode(std::string_view bytes);

}  // namespace placewise::perception
