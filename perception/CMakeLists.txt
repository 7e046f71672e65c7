find_package(CURL REQUIRED)

placewise_module(perception
  SOURCES detections.cc detector_service.cc scene_file_source.cc settle.cc simulated_detector.cc
  HEADERS detections.h detector_service.h scene_file_source.h scene_source.h settle.h
          simulated_detector.h
  DEPENDS placewise::scene Eigen3::Eigen
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json CURL::libcurl)
