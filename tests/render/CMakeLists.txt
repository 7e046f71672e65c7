placewise_test(render_tests SOURCES render_test.cc LIBS placewise::render opencv_core opencv_imgcodecs)
