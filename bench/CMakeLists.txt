# Benchmarks on the real sample corpus. See docs/benchmarks.md.
add_executable(mogra_bench_import import_bench.cpp)
target_link_libraries(mogra_bench_import PRIVATE mogra_db mogra_importers Threads::Threads
                                                 CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(mogra_bench_import PRIVATE
  MOGRA_BENCH_BUILD_TYPE="$<IF:$<BOOL:$<CONFIG>>,$<CONFIG>,none>"
  MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Smoke test so the benchmark cannot rot: one repetition on the corpus, no timing asserts (it
# passes when it runs and prints numbers; exit 77 = corpus missing = skipped). CTest's
# BUILD_TESTING decides; this project does not include(CTest), so MOGRA_BUILD_TESTS stands in
# when BUILD_TESTING is not defined.
if(DEFINED BUILD_TESTING)
  set(_mogra_bench_smoke ${BUILD_TESTING})
else()
  set(_mogra_bench_smoke ${MOGRA_BUILD_TESTS})
endif()
if(_mogra_bench_smoke)
  add_test(NAME bench_import_smoke COMMAND mogra_bench_import --reps 1)
  set_tests_properties(bench_import_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 600
    PASS_REGULAR_EXPRESSION "parse only +[0-9]+ +[0-9.]+")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_import_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()
include(label_accuracy.cmake)
include(example_search.cmake)

# Transition search (issues 5, 21): recall@10, latency and speed-up of the chosen search against brute force,
# per-symbol against global indexes, consecutive-clip sanity, synthetic 10×/100× scaling.
add_executable(mogra_bench_transitions transition_bench.cpp jittered_boundaries.cpp)
target_link_libraries(mogra_bench_transitions PRIVATE mogra_synth CLI11::CLI11 nlohmann_json::nlohmann_json)
add_dependencies(mogra_bench_transitions mogra)
target_compile_definitions(mogra_bench_transitions PRIVATE
  MOGRA_BENCH_BUILD_TYPE="$<IF:$<BOOL:$<CONFIG>>,$<CONFIG>,none>"
  MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(_mogra_bench_smoke)
  add_test(NAME bench_transitions_smoke COMMAND mogra_bench_transitions --quick)
  set_tests_properties(bench_transitions_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 600
    LABELS integration
    PASS_REGULAR_EXPRESSION "5. scaling")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_transitions_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()

# Grammar engine (issue 4): suggestion latency, validation throughput, Leo's memo on long takes.
add_executable(mogra_bench_grammar grammar_bench.cpp)
target_link_libraries(mogra_bench_grammar PRIVATE mogra_grammars CLI11::CLI11)
target_compile_definitions(mogra_bench_grammar PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(_mogra_bench_smoke)
  add_test(NAME bench_grammar_smoke COMMAND mogra_bench_grammar --symbols 20000 --reps 1)
  set_tests_properties(bench_grammar_smoke PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "validate \\(20-200 symbols\\) +[0-9.]+ M symbols/s")
endif()

# Synthesis (issue 6): time to a plausible scene per diagram and seed beside the paper's Table 2,
# and a convergence plot (SVG) for 1, 2 and 4 chains. Builds the curated database with
# scripts/build-library.sh and the mogra binary beside it unless --db names one.
# The counting operator new (allocations per outer iteration) is compiled into the executable.
add_executable(mogra_bench_synth synth_bench.cpp synth_library_scale.cpp jittered_boundaries.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp)
target_link_libraries(mogra_bench_synth PRIVATE mogra_synth mogra_grammars CLI11::CLI11
                                                nlohmann_json::nlohmann_json)
add_dependencies(mogra_bench_synth mogra)
target_compile_definitions(mogra_bench_synth PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(_mogra_bench_smoke)
  add_test(NAME bench_synth_smoke COMMAND mogra_bench_synth --quick
           --svg ${CMAKE_CURRENT_BINARY_DIR}/synth_convergence_smoke.svg)
  set_tests_properties(bench_synth_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 900
    LABELS integration
    PASS_REGULAR_EXPRESSION "diagram +players +\\| +chars +inst +frames")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_synth_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()

# The tactics board (issue 14): from-scratch and path-end-edit latency through the server, and
# other API requests while syntheses run. The page's own latency: bench/board_latency.mjs.
add_executable(mogra_bench_board board_bench.cpp)
target_link_libraries(mogra_bench_board PRIVATE mogra_annotate_server mogra_core CLI11::CLI11
                                                nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)
add_dependencies(mogra_bench_board mogra)
target_compile_definitions(mogra_bench_board PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(_mogra_bench_smoke)
  add_test(NAME bench_board_smoke COMMAND mogra_bench_board --edits 1)
  set_tests_properties(bench_board_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 900
    LABELS integration
    PASS_REGULAR_EXPRESSION "path-end edits \\(7\\): sampler median")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_board_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()

# The annotator's learning loop (issue 15, point 3): confirm / correction latency through the
# server on a 10,000-clip database of the Bandai takes. Smoke test: 1,000 clips, 3 edits of each kind.
add_executable(mogra_bench_learning learning_loop_bench.cpp)
target_link_libraries(mogra_bench_learning PRIVATE mogra_annotate_server mogra_db CLI11::CLI11
                                                   nlohmann_json::nlohmann_json PkgConfig::HTTPLIB Threads::Threads)
target_compile_definitions(mogra_bench_learning PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(_mogra_bench_smoke)
  add_test(NAME bench_learning_smoke COMMAND mogra_bench_learning --clips 1000 --confirmed 50 --edits 3)
  set_tests_properties(bench_learning_smoke PROPERTIES
    SKIP_RETURN_CODE 77
    TIMEOUT 600
    LABELS integration
    PASS_REGULAR_EXPRESSION "check: consistent")
  if(DEFINED MOGRA_SAMPLES)
    set_property(TEST bench_learning_smoke PROPERTY ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}")
  endif()
endif()

# Takes at scale (issue 15): a synthetic 10,000-take database (--make-db, which the page's bench
# bench/take_browser.mjs and the e2e test of the take browser use) and the listing's query times.
add_executable(mogra_bench_takes take_browser_bench.cpp)
target_link_libraries(mogra_bench_takes PRIVATE mogra_db mogra_grammars CLI11::CLI11)
target_compile_definitions(mogra_bench_takes PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(_mogra_bench_smoke)
  add_test(NAME bench_takes_smoke COMMAND mogra_bench_takes --takes 400 --reps 1)
  set_tests_properties(bench_takes_smoke PROPERTIES TIMEOUT 300
    PASS_REGULAR_EXPRESSION "next take to label \\+ its position +[0-9.]+")
endif()

# The take store's layouts (issue 18): size per corpus and layout, import rate, read latency.
add_executable(mogra_bench_storage storage_bench.cpp)
target_link_libraries(mogra_bench_storage PRIVATE mogra_db CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(mogra_bench_storage PRIVATE
  MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Import MB/s per capture format on Blender's glTF and FBX files (issue 20; docs/benchmarks.md).
add_executable(mogra_bench_formats formats_bench.cpp)
target_link_libraries(mogra_bench_formats PRIVATE mogra_importers CLI11::CLI11)
target_compile_definitions(mogra_bench_formats PRIVATE MOGRA_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
