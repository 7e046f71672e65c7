# Top-down pictures of scenes (OpenCV drawing), written as PNG with libpng.
find_package(PNG REQUIRED)

placewise_module(render
  SOURCES png.cc render.cc
  HEADERS png.h render.h
  DEPENDS placewise::scene
  PRIVATE_DEPENDS opencv_core opencv_imgproc PNG::PNG)
