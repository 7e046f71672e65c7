placewise_test(scene_tests
  SOURCES catalog_test.cc limits_test.cc mesh_io_test.cc polygon_test.cc scene_io_test.cc
          shape_test.cc
  LIBS placewise::scene nlohmann_json::nlohmann_json)
