include(GoogleTest)

# The sample corpus (real captures). Tests that need it skip when it is absent.
if(DEFINED ENV{MOGRA_SAMPLES})
  set(MOGRA_SAMPLES_DEFAULT "$ENV{MOGRA_SAMPLES}")
else()
  get_filename_component(MOGRA_SAMPLES_DEFAULT "${PROJECT_SOURCE_DIR}/../shared/mocap" ABSOLUTE)
endif()
set(MOGRA_SAMPLES "${MOGRA_SAMPLES_DEFAULT}" CACHE PATH "Sample motion-capture corpus")

# mogra_test(NAME SOURCES... LIBS ...): one GoogleTest executable, tests discovered by CTest.
function(mogra_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mogra_test_support ${ARG_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name}
    PROPERTIES ENVIRONMENT "MOGRA_SAMPLES=${MOGRA_SAMPLES};MOGRA_BIN=$<TARGET_FILE:mogra>"
    DISCOVERY_TIMEOUT 60)
endfunction()

add_library(mogra_test_support STATIC support/test_support.cpp support/reference_fk.cpp)
target_link_libraries(mogra_test_support PUBLIC mogra_options mogra_core mogra_importers GTest::gtest)

add_subdirectory(core)
add_subdirectory(parser)
add_subdirectory(importers)
add_subdirectory(db)
add_subdirectory(cli)
add_subdirectory(realdata)
