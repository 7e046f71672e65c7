placewise_module(scene
  SOURCES catalog.cc hull.cc names.cc polygon.cc scene.cc scene_io.cc shape.cc
  HEADERS catalog.h error.h names.h polygon.h scene.h scene_io.h shape.h
  DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json CGAL::CGAL pcl_common pcl_io pcl_filters)
target_include_directories(placewise_scene SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
placewise_embed(TARGET placewise_scene NAMESPACE placewise::scene SYMBOL kYcbModelsJson
                FILE data/ycb_models.json)
placewise_embed(TARGET placewise_scene NAMESPACE placewise::scene SYMBOL kCatalogJson
                FILE data/catalog.json)
