placewise_module(perception
  SOURCES camera.cc cloud.cc rgbd.cc
  HEADERS camera.h cloud.h rgbd.h scene_source.h settle.h
  DEPENDS placewise::scene
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs
                  opencv_calib3d pcl_common pcl_io pcl_filters pcl_sample_consensus
                  pcl_segmentation pcl_search pcl_kdtree)
target_include_directories(placewise_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
