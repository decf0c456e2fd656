# tests for body (joint names, dialects, body joints, facing, contacts, joint maps); the corpus
# parts skip when the sample corpus is missing.
add_library(mogra_body_test_support STATIC humanoid.cpp)
target_link_libraries(mogra_body_test_support PUBLIC mogra_test_support mogra_body)

mogra_test(body_test SOURCES joint_names_test.cpp dialects_test.cpp body_joints_test.cpp
                             contacts_test.cpp
           LIBS mogra_body_test_support)
# The body mesh of the glTF writers: well-formed, blended, sized by the skeleton, on real takes.
mogra_test(body_mesh_test SOURCES body_mesh_test.cpp LIBS mogra_body_test_support)
# A new dialect taught once reaches contacts, key joints, boundary and label features.
mogra_test(body_new_dialect_test SOURCES new_dialect_test.cpp
           LIBS mogra_body_test_support mogra_synth mogra_annotate)
