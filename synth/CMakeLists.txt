# synth: boundary features, the transition cost (g_smooth) and the boundary-pose index (issue 5);
# synthesis: clip library, scene evaluation, the sampler, post-processing and outputs (issue 6).
add_library(mogra_synth
  boundary_features.cpp
  transition_cost.cpp
  exhaustive_search.cpp
  transition_index.cpp
  boundary_collection.cpp
  index_store.cpp
  cost_matrix.cpp
  clip_library.cpp
  clip_trims.cpp
  clip_variants.cpp
  clip_tracks.cpp
  body_capsules.cpp
  role_matching.cpp
  scene.cpp
  scene_instantiate.cpp
  scene_sampling.cpp
  scene_constraints.cpp
  scene_energy.cpp
  action_alignment.cpp
  sampler.cpp
  sampler_bootstrap.cpp
  sampler_run.cpp
  scene_motion.cpp
  scene_bodies.cpp
  body_separation.cpp
  ball_track.cpp
  scene_measures.cpp
  synthesis.cpp
  synthesis_output.cpp
  actions_json.cpp
  png.cpp
  raster.cpp
  contact_sheet.cpp
  player_colours.cpp
  diagram_reader.cpp
  diagram_compile.cpp
  diagram_roles.cpp
  court_svg.cpp
  court_svg_labels.cpp
  weights_json.cpp
)
target_link_libraries(mogra_synth PUBLIC mogra_db mogra_body mogra_grammars)
find_package(flann REQUIRED)
target_link_libraries(mogra_synth PRIVATE flann::flann_cpp OpenEXR::OpenEXR nlohmann_json::nlohmann_json)
