# Every way a scene reaches placewise besides a hand-written file, in two libraries:
# - perception: camera-frame detections, the simulated detector, a detector service (libcurl),
#   settling objects on the table; light enough for every command to load.
# - perception_cloud: point clouds (PCL; CGAL hulls through scene/), the camera model and the
#   synthetic RGB-D renderer (OpenCV). PCL brings VTK and some 60 shared libraries, so the
#   command line loads this part as a plug-in, for `scene import --cloud` and `scene render-rgbd`
#   only (cli/cloud_plugin.cc).
find_package(CURL REQUIRED)

placewise_module(perception
  SOURCES detections.cc detector_service.cc scene_file_source.cc settle.cc simulated_detector.cc
  HEADERS detections.h detector_service.h scene_file_source.h scene_source.h settle.h
          simulated_detector.h
  DEPENDS placewise::scene Eigen3::Eigen
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json CURL::libcurl)

placewise_module(perception_cloud FOLDER perception
  SOURCES camera.cc cloud.cc rgbd.cc
  HEADERS camera.h cloud.h rgbd.h
  DEPENDS placewise::perception placewise::scene Eigen3::Eigen
  # render: only its PNG writer (render/png.h)
  PRIVATE_DEPENDS placewise::render nlohmann_json::nlohmann_json opencv_core opencv_imgproc
                  opencv_calib3d pcl_common pcl_io pcl_filters pcl_sample_consensus
                  pcl_segmentation pcl_search pcl_kdtree)
target_include_directories(placewise_perception_cloud SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
