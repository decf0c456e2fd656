# body: what a skeleton's joints are as parts of a human body (dialects, the joint-name
# normaliser, pelvis/legs/hands/head), facing, foot contacts, joint maps between dialects and the
# skinned body mesh of the glTF writers.
# Below annotate and synth; depends on core only.
add_library(mogra_body
  joint_names.cpp
  dialects.cpp
  body_joints.cpp
  facing.cpp
  contacts.cpp
  joint_maps.cpp
  body_mesh.cpp
  body_pieces.cpp
)
target_link_libraries(mogra_body PUBLIC mogra_core)
