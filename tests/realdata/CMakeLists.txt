mogra_test(realdata_test SOURCES realdata_test.cpp LIBS mogra_db mogra_importers LABELS integration)
# The take store on every shared take (issue 18): bit-exact, lossy bound, size thresholds.
mogra_test(realdata_storage_test SOURCES storage_test.cpp LIBS mogra_db mogra_importers LABELS integration)
target_compile_definitions(realdata_storage_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
