placewise_test(perception_tests
  SOURCES detections_test.cc imported_scene_test.cc scene_file_source_test.cc settle_test.cc
          simulated_detector_test.cc
          source_contract.h
  LIBS placewise::perception placewise::solver nlohmann_json::nlohmann_json)

# The detector-service client against a loopback fake server (cpp-httplib through pkg-config, as
# in tests/agent).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
placewise_test(perception_service_tests
  SOURCES detector_service_test.cc
  LIBS placewise::perception nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB Threads::Threads)

# The camera model, the synthetic RGB-D renderer and point clouds → scenes.
placewise_test(perception_cloud_tests
  SOURCES camera_test.cc rgbd_test.cc cloud_test.cc
  LIBS placewise::perception_cloud placewise_testing opencv_core opencv_imgcodecs)
