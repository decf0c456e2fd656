# synth: boundary features, transition cost and index (issue 5).
mogra_test(synth_features_test SOURCES boundary_features_test.cpp LIBS mogra_synth mogra_importers)
mogra_test(synth_index_test SOURCES transition_index_test.cpp index_store_test.cpp exhaustive_search_test.cpp
           LIBS mogra_synth mogra_importers)
# Builds a database of the whole corpus with the mogra binary: slow-ish, integration.
mogra_test(synth_realdata_test SOURCES realdata_transitions_test.cpp LIBS mogra_synth
           LABELS integration)
add_library(mogra_tiny_library STATIC tiny_library.cpp)
target_link_libraries(mogra_tiny_library PUBLIC mogra_test_support mogra_synth mogra_grammars mogra_importers)
mogra_test(synth_sampler_test SOURCES sampler_test.cpp LIBS mogra_tiny_library)
# Replaces the global operator new to count allocations: its own executable.
mogra_test(synth_sampler_allocation_test SOURCES sampler_allocation_test.cpp
           ../support/allocation_counter.cpp LIBS mogra_tiny_library)
mogra_test(synth_action_alignment_test SOURCES action_alignment_test.cpp LIBS mogra_synth)
# The collision model against brute force.
mogra_test(synth_body_capsules_test SOURCES body_capsules_test.cpp LIBS mogra_synth mogra_importers)
# The curated basketball library (examples/basketball_library.csv) and LoadClipLibrary: imports
# the corpus with the mogra binary, so integration.
mogra_test(synth_clip_library_test SOURCES clip_library_test.cpp
           LIBS mogra_synth mogra_grammars mogra_annotate LABELS integration)
target_compile_definitions(synth_clip_library_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Tactics diagrams: the shipped examples, every infeasible example's reason, reader errors, fuzz.
mogra_test(synth_diagram_test SOURCES diagram_test.cpp LIBS mogra_synth mogra_grammars
           nlohmann_json::nlohmann_json)
target_compile_definitions(synth_diagram_test PRIVATE
  MOGRA_GRAMMARS_DIR="${PROJECT_SOURCE_DIR}/grammars" MOGRA_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples/diagrams")
mogra_test(synth_court_svg_test SOURCES court_svg_test.cpp LIBS mogra_synth)
# Issue 22 item 16: court.svg of every shipped diagram, synthesised from the curated library.
mogra_test(synth_court_svg_diagrams_test SOURCES court_svg_diagrams_test.cpp LIBS mogra_synth mogra_grammars
           LABELS integration)
target_compile_definitions(synth_court_svg_diagrams_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mogra_test(synth_weights_test SOURCES weights_json_test.cpp LIBS mogra_synth nlohmann_json::nlohmann_json)
target_compile_definitions(synth_weights_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Synthesis end to end on the curated library (builds it with scripts/build-library.sh).
mogra_test(synth_synthesis_test SOURCES synthesis_test.cpp LIBS mogra_synth mogra_grammars LABELS integration)
target_compile_definitions(synth_synthesis_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# mogra synth end to end through the CLI, and the Khronos validator on its scene.glb.
add_test(NAME synth_scene_validator
  COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:mogra> -DSOURCE=${PROJECT_SOURCE_DIR} -DSAMPLES=${MOGRA_SAMPLES}
          -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/synth_scene_validator
          -P ${CMAKE_CURRENT_SOURCE_DIR}/synth_scene_validate.cmake)
set_tests_properties(synth_scene_validator PROPERTIES LABELS "node;integration" TIMEOUT 600)
