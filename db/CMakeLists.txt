add_library(mogra_db
  sqlite.cpp
  schema.cpp
  sha256.cpp
  skeleton_json.cpp
  take_store.cpp
  take_exr_encode.cpp
  library.cpp
  import.cpp
  check.cpp
  annotation_log.cpp
  log_replay.cpp
  clip_edit.cpp
  clips.cpp
  events.cpp
  relations.cpp
  relate.cpp
  label_tracks.cpp
  take_actions.cpp
  segmentation.cpp
  records_json.cpp
)
target_link_libraries(mogra_db
  PUBLIC mogra_core mogra_importers mogra_annotate mogra_grammars nlohmann_json::nlohmann_json
  PRIVATE SQLite::SQLite3 OpenEXR::OpenEXR OpenEXR::OpenEXRCore PkgConfig::Deflate OpenSSL::Crypto Threads::Threads)
