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

# mogra_bench_effort: labelling effort with the learning loop (issue 15, point 4): confirmations
# to 90% / 95% right on a new session, tool order against random, and the learning curve (SVG).
add_executable(mogra_bench_effort labelling_effort_bench.cpp)
target_link_libraries(mogra_bench_effort PRIVATE mogra_annotate mogra_importers CLI11::CLI11)
target_compile_definitions(mogra_bench_effort PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(_mogra_bench_smoke)
  add_test(NAME bench_effort_smoke
           COMMAND mogra_bench_effort --styles 2 --random-runs 2 --no-cold-start
                   --svg ${CMAKE_CURRENT_BINARY_DIR}/effort_smoke.svg)
  set_tests_properties(bench_effort_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    PASS_REGULAR_EXPRESSION "sessions at 95% right after confirming")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_effort_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()
