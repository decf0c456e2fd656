add_library(mogra_core
  skeleton.cpp
  skeleton_tree.cpp
  fk.cpp
  pose_stream.cpp
  units.cpp
  file_io.cpp
  json_nesting.cpp
  euler.cpp
  label_choice.cpp
  symmetric_eigen.cpp
)
target_link_libraries(mogra_core PUBLIC mogra_options glm::glm)
