# mogra_bench_examples: segmentation by example on Bandai Namco dataset 1 (leave one style out)
# and the CMU basketball dribbles (issue 15, point 1). See example_search_bench.cpp.
add_executable(mogra_bench_examples example_search_bench.cpp)
target_link_libraries(mogra_bench_examples PRIVATE mogra_annotate mogra_importers CLI11::CLI11)
target_compile_definitions(mogra_bench_examples PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Smoke test (two held-out styles, no distractors): it passes when it runs and prints the
# overall line; no accuracy threshold here. Exit 77 = corpus missing = skipped.
if(_mogra_bench_smoke)
  add_test(NAME bench_examples_smoke
           COMMAND mogra_bench_examples --styles 2 --no-distractors)
  set_tests_properties(bench_examples_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 300
    PASS_REGULAR_EXPRESSION "overall +[0-9]+ +[0-9]+ +[0-9]+")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_examples_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()
