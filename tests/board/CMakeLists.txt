# The tactics board (issue 14): its engine in process, and its HTTP API against a server.
pkg_check_modules(BOARD_TEST_LIBZIP REQUIRED IMPORTED_TARGET libzip)
mogra_test(board_unit_test SOURCES zip_archive_test.cpp diagram_store_test.cpp
           LIBS mogra_board PkgConfig::BOARD_TEST_LIBZIP)
# Every endpoint and rejection on a small database without a clip library (fast: also under
# ASan), then synthesis through the API on the curated library (builds it from the corpus).
mogra_test(board_api_test SOURCES api_test.cpp board_api_fixture.cpp
           LIBS mogra_annotate_server mogra_board mogra_db mogra_importers nlohmann_json::nlohmann_json
                PkgConfig::HTTPLIB PkgConfig::BOARD_TEST_LIBZIP
           LABELS "unit;board")
target_compile_definitions(board_api_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mogra_test(board_synthesis_test SOURCES synthesis_api_test.cpp board_api_fixture.cpp
           LIBS mogra_annotate_server mogra_board mogra_db mogra_importers nlohmann_json::nlohmann_json
                PkgConfig::HTTPLIB PkgConfig::BOARD_TEST_LIBZIP
           LABELS "integration;board")
target_compile_definitions(board_synthesis_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
