# board: the tactics board's engine (issue 14): live diagram checks, syntheses on worker threads
# with progress and cancellation over warm resources, per-board state, downloads (libzip for the
# BVH archive), saved diagrams in <db>/diagrams/, and the shipped diagrams embedded.
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)

set(examples_dir "${PROJECT_SOURCE_DIR}/examples/diagrams")
set(example_files pass_and_shoot.json screen.json backdoor.json give_and_go.json double_team.json
                  passing_drills.json weave_pass.json)
set(example_sources "")
foreach(file IN LISTS example_files)
  list(APPEND example_sources "${examples_dir}/${file}")
endforeach()
set(examples_cpp "${CMAKE_CURRENT_BINARY_DIR}/board_examples.cpp")
add_custom_command(
  OUTPUT "${examples_cpp}"
  COMMAND ${CMAKE_COMMAND} -DOUT=${examples_cpp} -DWEB_DIR=${examples_dir} "-DFILES=${example_files}"
          -DFUNCTION=BoardExampleFiles -DSYMBOL=mogra_board_example
          -P ${PROJECT_SOURCE_DIR}/annotate/server/embed_web.cmake
  DEPENDS ${example_sources} ${PROJECT_SOURCE_DIR}/annotate/server/embed_web.cmake
  COMMENT "Embedding the shipped diagrams"
  VERBATIM)

add_library(mogra_board board_service.cpp board_files.cpp board_json.cpp diagram_store.cpp
                        zip_archive.cpp "${examples_cpp}")
target_link_libraries(mogra_board PUBLIC mogra_synth mogra_db mogra_grammars mogra_core
                                         nlohmann_json::nlohmann_json
                                  PRIVATE PkgConfig::LIBZIP Threads::Threads)
