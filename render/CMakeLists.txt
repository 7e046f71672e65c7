placewise_module(render
  SOURCES render.cc
  HEADERS render.h
  DEPENDS placewise::scene
  PRIVATE_DEPENDS opencv_core opencv_imgproc opencv_imgcodecs)
