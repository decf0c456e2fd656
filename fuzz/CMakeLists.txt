# fuzz: the fuzz targets (fuzz_targets.h). The functions are a library in every build, so that
# the regression test (tests/fuzz) replays kept inputs through them; with MOGRA_FUZZ=ON (clang),
# each also becomes a libFuzzer executable mogra_fuzz_<name>. scripts/fuzz.sh runs them.
add_library(mogra_fuzz_targets STATIC
  fuzz_targets.cpp
  bvh_fuzz.cpp
  grammar_fuzz.cpp
  diagram_fuzz.cpp
  label_track_fuzz.cpp
  weights_fuzz.cpp
  api_fuzz.cpp
  take_file_fuzz.cpp
  gltf_fuzz.cpp
  fbx_fuzz.cpp
)
target_link_libraries(mogra_fuzz_targets PUBLIC mogra_options mogra_core mogra_importers
                      mogra_grammars mogra_annotate mogra_annotate_server mogra_synth mogra_db
                      nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(mogra_fuzz_targets PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(MOGRA_FUZZ)
  foreach(target Bvh Grammar Diagram LabelTrack Weights Api TakeFile Gltf Fbx)
    string(REGEX REPLACE "([a-z])([A-Z])" "\\1_\\2" name "${target}")
    string(TOLOWER "${name}" name)
    add_executable(mogra_fuzz_${name} libfuzzer_main.cpp)
    target_compile_definitions(mogra_fuzz_${name} PRIVATE MOGRA_FUZZ_TARGET=${target})
    target_link_libraries(mogra_fuzz_${name} PRIVATE mogra_fuzz_targets)
    target_link_options(mogra_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
