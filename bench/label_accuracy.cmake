# mogra_bench_labels: clip-label accuracy of kNN propagation and of the rules on Bandai Namco
# dataset 1, leave one style out (issue 3, "Accuracy benchmark"). See label_accuracy_bench.cpp.
add_executable(mogra_bench_labels label_accuracy_bench.cpp)
target_link_libraries(mogra_bench_labels PRIVATE mogra_annotate mogra_importers CLI11::CLI11
                                                 nlohmann_json::nlohmann_json)
target_compile_definitions(mogra_bench_labels PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Smoke test (three styles, contacts segmenter only): it passes when it runs and prints the
# accuracy line; no accuracy threshold here (tests/annotate/knn_labels_test.cpp has one).
# Exit 77 = corpus missing = skipped. _mogra_bench_smoke comes from bench/CMakeLists.txt.
if(_mogra_bench_smoke)
  add_test(NAME bench_labels_smoke
           COMMAND mogra_bench_labels --styles 3 --segmenter contacts)
  set_tests_properties(bench_labels_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    PASS_REGULAR_EXPRESSION "overall +[0-9]+ +kNN +[0-9.]+")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_labels_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()
