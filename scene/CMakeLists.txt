placewise_module(scene
  SOURCES catalog.cc hull.cc limits.cc names.cc polygon.cc scene.cc mesh_io.cc scene_io.cc shape.cc
  HEADERS catalog.h error.h limits.h names.h polygon.h mesh_io.h scene.h scene_io.h shape.h
  DEPENDS Eigen3::Eigen
  PRIVATE_DEPENDS nlohmann_json::nlohmann_json CGAL::CGAL)
placewise_embed(TARGET placewise_scene NAMESPACE placewise::scene SYMBOL kYcbModelsJson
                FILE data/ycb_models.json)
placewise_embed(TARGET placewise_scene NAMESPACE placewise::scene SYMBOL kCatalogJson
                FILE data/catalog.json)
