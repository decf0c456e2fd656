mogra_test(db_take_store_test SOURCES take_store_test.cpp LIBS mogra_db mogra_importers)
mogra_test(db_schema_test SOURCES schema_test.cpp LIBS mogra_db)
mogra_test(db_library_test SOURCES library_test.cpp LIBS mogra_db mogra_importers)
# The crash points are the test's: a test-only importer kills itself at a named protocol step.
add_executable(mogra_crash_import crash_import.cpp)
target_link_libraries(mogra_crash_import PRIVATE mogra_options mogra_db)
mogra_test(db_crash_test SOURCES crash_test.cpp LIBS mogra_db nlohmann_json::nlohmann_json LABELS integration)
add_dependencies(db_crash_test mogra_crash_import)
mogra_test(db_clips_test SOURCES clips_test.cpp LIBS mogra_db)
mogra_test(db_label_propagation_test SOURCES label_propagation_test.cpp LIBS mogra_db)
mogra_test(db_take_listing_test SOURCES take_listing_test.cpp LIBS mogra_db mogra_importers)
target_compile_definitions(db_take_listing_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
mogra_test(db_annotation_rules_test SOURCES annotation_rules_test.cpp LIBS mogra_db mogra_annotate)
# kill -9 during segment, propagate, index, relate and synth; full disk and read-only database.
# One CTest test for the whole binary: its sample databases are built once per process.
add_executable(db_hostile_conditions_test operations_crash_test.cpp storage_failure_test.cpp
               sample_databases.cpp)
target_link_libraries(db_hostile_conditions_test PRIVATE mogra_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(db_hostile_conditions_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(db_hostile_conditions_test mogra)
add_test(NAME db_hostile_conditions COMMAND db_hostile_conditions_test)
set_tests_properties(db_hostile_conditions PROPERTIES ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}"
                     LABELS integration TIMEOUT 2400)
mogra_test(db_tracks_test SOURCES tracks_test.cpp LIBS mogra_db)
# Layout 2 of the take store (issue 18): codec, chunk-boundary reads, old files, lossy bound.
mogra_test(db_take_layout_test SOURCES take_layout_test.cpp LIBS mogra_db mogra_importers OpenEXR::OpenEXR)
# mogra migrate: old databases rewritten, killed at each protocol step and resumed.
mogra_test(db_take_migration_test SOURCES take_migration_test.cpp LIBS mogra_db mogra_importers)
