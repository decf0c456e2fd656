# tests for annotate (foot joints, contacts, segmenters, label rules); they read the sample
# corpus and skip when it is missing.
add_library(mogra_annotate_test_support STATIC annotate_test_support.cpp)
target_link_libraries(mogra_annotate_test_support PUBLIC mogra_test_support mogra_annotate
                                                         mogra_importers)

mogra_test(annotate_contacts_test SOURCES contacts_test.cpp foot_joints_test.cpp
           LIBS mogra_annotate_test_support)
mogra_test(annotate_segment_test SOURCES segment_test.cpp LIBS mogra_annotate_test_support)
mogra_test(annotate_rules_test SOURCES rules_test.cpp LIBS mogra_annotate_test_support)
include(label_track.cmake)
mogra_test(annotate_partner_pose_test SOURCES partner_pose_test.cpp LIBS mogra_annotate_test_support)
include(knn_labels.cmake)
