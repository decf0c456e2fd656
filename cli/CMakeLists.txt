add_executable(mogra
  main.cpp
  context.cpp
  suggest.cpp
  symbols.cpp
  cmd_events.cpp
  output.cpp
  cmd_takes.cpp
  cmd_import.cpp
  cmd_export.cpp
  cmd_check.cpp
  cmd_migrate.cpp
  cmd_clips.cpp
  cmd_segment.cpp
  cmd_relate.cpp
  cmd_propagate.cpp
  cmd_grammar.cpp
  cmd_synth.cpp
  cmd_diagram.cpp
  cmd_index.cpp
  cmd_annotate.cpp
  cmd_agreement.cpp
)
target_link_libraries(mogra PRIVATE mogra_grammars mogra_db mogra_importers mogra_annotate mogra_synth mogra_annotate_server CLI11::CLI11 nlohmann_json::nlohmann_json)
# The default grammar (DefaultGrammarPath) falls back to the source tree's grammars/.
target_compile_definitions(mogra PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
