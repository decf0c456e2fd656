# annotate: Take → clip boundaries and label proposals (issue 3), on body's joints and contacts.
add_library(mogra_annotate
  segment.cpp
  segment_take.cpp
  rules.cpp
  session_gaits.cpp
  label_track.cpp
  label_track_csv.cpp
  label_track_json.cpp
  label_track_babel.cpp
  label_track_writers.cpp
  partner_pose.cpp
  knn_labels.cpp
  label_loop.cpp
  motion_features.cpp
  subsequence_dtw.cpp
  example_search.cpp
  agreement.cpp
)
target_link_libraries(mogra_annotate PUBLIC mogra_body mogra_core)
# label_track.cpp reads JSON label tracks; nlohmann stays out of the public headers.
target_link_libraries(mogra_annotate PRIVATE nlohmann_json::nlohmann_json)
# knn_labels.cpp indexes clip features with FLANN (header-based C++ API; libflann-dev).
find_package(flann REQUIRED)
target_link_libraries(mogra_annotate PRIVATE flann::flann_cpp)
