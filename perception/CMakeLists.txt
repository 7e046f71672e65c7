# Every way a scene reaches placewise besides a hand-written file: camera-frame detections, the
# simulated detector, a detector service (libcurl), point clouds (PCL; CGAL hulls through
# scene/), the camera model and the synthetic RGB-D renderer (OpenCV).
find_package(CURL REQUIRED)

placewise_module(perception
  SOURCES camera.cc cloud.cc detections.cc detector_service.cc rgbd.cc scene_file_source.cc
          settle.cc simulated_detector.cc
  HEADERS camera.h cloud.h detections.h detector_service.h rgbd.h scene_file_source.h
          scene_source.h settle.h simulated_detector.h
  DEPENDS placewise::scene Eigen3::Eigen
  # render: only its PNG writer (render/png.h)
  PRIVATE_DEPENDS placewise::render nlohmann_json::nlohmann_json CURL::libcurl opencv_core
                  opencv_imgproc opencv_calib3d pcl_common pcl_io pcl_filters
                  pcl_sample_consensus pcl_segmentation pcl_search pcl_kdtree)
target_include_directories(placewise_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
