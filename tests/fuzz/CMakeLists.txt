# Regression inputs of the fuzz targets (tests/fuzz/<target>/, one file per finding) and the seed
# corpora, replayed through the same functions as the libFuzzer executables (fuzz/).
mogra_test(fuzz_regression_test SOURCES fuzz_regression_test.cpp LIBS mogra_fuzz_targets)
target_compile_definitions(fuzz_regression_test PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
