# The annotator's HTTP API, in process: a server on a free loopback port, an httplib client.
mogra_test(annotate_server_test SOURCES api_test.cpp
           LIBS mogra_annotate_server mogra_db mogra_importers nlohmann_json::nlohmann_json PkgConfig::HTTPLIB
           LABELS "integration;annotate")
target_compile_definitions(annotate_server_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# `mogra annotate` refuses to open the database to the network without a token.
foreach(case IN ITEMS "no_token|2|--token|annotate|--bind|0.0.0.0"
                      "short_token|2|at least 8 characters|annotate|--bind|0.0.0.0|--token|abc"
                      "help|0|--bind.*--token|annotate|--help"
                      "no_database|1|no mogra database|--db|/nonexistent/a.mogra|annotate|--port|0")
  string(REPLACE "|" ";" parts "${case}")
  list(POP_FRONT parts name code match)
  string(REPLACE ";" "|" args "${parts}")
  add_test(NAME cli_annotate_${name}
           COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:mogra>|${args}" -DEXPECT_CODE=${code}
                   "-DEXPECT_MATCH=${match}" -P ${PROJECT_SOURCE_DIR}/tests/cli/run_cli.cmake)
  set_tests_properties(cli_annotate_${name} PROPERTIES LABELS "unit;cli" ENVIRONMENT "MOGRA_DB=")
endforeach()
