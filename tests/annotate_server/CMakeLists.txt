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

# The annotator under load, killed under load, on a full and a read-only disk: a `mogra annotate`
# process and 16 HTTP clients (tests/annotate_server/load_test.cpp). make test runs 5 s of load
# and 20 kills; make soak runs MOGRA_LOAD_SECONDS=60.
add_executable(annotate_load_test load_test.cpp)
target_link_libraries(annotate_load_test PRIVATE mogra_test_support mogra_db nlohmann_json::nlohmann_json
                      PkgConfig::HTTPLIB Threads::Threads GTest::gtest_main)
add_dependencies(annotate_load_test mogra)
gtest_discover_tests(annotate_load_test
  PROPERTIES ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}" LABELS "integration;annotate" TIMEOUT 900
  DISCOVERY_TIMEOUT 60)
