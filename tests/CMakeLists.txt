include(GoogleTest)

# The sample corpus (real captures). Tests that need it skip when it is absent.
if(DEFINED ENV{MOGRA_SAMPLES})
  set(MOGRA_SAMPLES_DEFAULT "$ENV{MOGRA_SAMPLES}")
else()
  get_filename_component(MOGRA_SAMPLES_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/mocap" ABSOLUTE)
endif()
set(MOGRA_SAMPLES "${MOGRA_SAMPLES_DEFAULT}" CACHE PATH "Sample motion-capture corpus")

# mogra_test(NAME SOURCES... LIBS ... [LABELS ...]): one GoogleTest executable whose tests CTest
# discovers. LABELS defaults to "unit" (the set the sanitizer build runs); slow end-to-end suites
# say "integration".
function(mogra_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mogra_test_support ${ARG_LIBS} GTest::gtest_main)
  add_dependencies(${name} mogra)
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES}"  # one entry: CMake 3.25 splits lists here
               LABELS "${ARG_LABELS}"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_library(mogra_test_support STATIC support/test_support.cpp support/reference_fk.cpp
                                      support/process.cpp support/sample_takes.cpp)
target_link_libraries(mogra_test_support PUBLIC mogra_options mogra_core mogra_importers GTest::gtest)
target_compile_definitions(mogra_test_support PRIVATE MOGRA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_subdirectory(core)
add_subdirectory(body)
add_subdirectory(parser)
add_subdirectory(importers)
add_subdirectory(db)
add_subdirectory(cli)
add_subdirectory(realdata)
add_subdirectory(annotate)
add_subdirectory(grammars)
add_subdirectory(synth)
add_subdirectory(annotate_server)
add_subdirectory(board)
add_subdirectory(e2e)
add_subdirectory(fuzz)
add_subdirectory(python)
