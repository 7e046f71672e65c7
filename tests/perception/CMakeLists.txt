placewise_test(perception_cloud_tests
  SOURCES camera_test.cc rgbd_test.cc cloud_test.cc
  LIBS placewise::perception placewise_testing opencv_core opencv_imgcodecs)
