add_library(mogra_importers
  bvh_reader.cpp
  bvh_import.cpp
  bvh_writer.cpp
  gltf_writer.cpp
  gltf_scene_writer.cpp
  csv_writer.cpp
  take_builder.cpp
  node_animation.cpp
  gltf_import.cpp
  fbx_preflight.cpp
  fbx_import.cpp
  capture_import.cpp
)
target_link_libraries(mogra_importers PUBLIC mogra_core PRIVATE mogra_body TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
  assimp::assimp PkgConfig::Deflate)
