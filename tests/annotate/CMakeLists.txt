# tests for annotate (segmenters, label rules, label tracks, partner poses, kNN labels); they read
# the sample corpus and skip when it is missing. Foot joints and contacts are body's (tests/body).
mogra_test(annotate_segment_test SOURCES segment_test.cpp LIBS mogra_annotate)
mogra_test(annotate_rules_test SOURCES rules_test.cpp LIBS mogra_annotate)
include(label_track.cmake)
mogra_test(annotate_partner_pose_test SOURCES partner_pose_test.cpp LIBS mogra_annotate)
include(knn_labels.cmake)
mogra_test(annotate_example_search_test SOURCES example_search_test.cpp LIBS mogra_annotate)
target_compile_definitions(annotate_example_search_test PRIVATE
  MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mogra_test(annotate_agreement_test SOURCES agreement_test.cpp LIBS mogra_annotate)
