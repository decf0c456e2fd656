# End-to-end tests of the annotator and of the tactics board (drawn with the mouse and with the
# keyboard, synthesised, validated, edited) in headless Chromium (label e2e: not in the sanitizer
# pass). They take one Chromium at a time (RESOURCE_LOCK chromium), while the other tests run
# beside them: none of them asserts a time, and RUN_SERIAL left one of CI's two cores idle for the
# seven minutes they take together.
# Each file builds its own database and server (tests/e2e/harness.mjs); take_browser generates a
# 10,000-take database with mogra_bench_takes --make-db.
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  foreach(name IN ITEMS annotator annotator_keys annotator_timeline annotator_examples annotator_learning annotator_agreement board)
    add_test(NAME e2e_${name} COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.e2e.mjs)
    set_tests_properties(e2e_${name} PROPERTIES
      LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK chromium
      ENVIRONMENT "MOGRA_BIN=$<TARGET_FILE:mogra>;MOGRA_SAMPLES=${MOGRA_SAMPLES};E2E_OUT=${CMAKE_CURRENT_BINARY_DIR}/artefacts;NODE_TOOLS=${PROJECT_SOURCE_DIR}/tools")
  endforeach()
  if(MOGRA_BUILD_BENCH)  # its database comes from the bench's generator
    add_test(NAME e2e_take_browser COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/take_browser.e2e.mjs)
    set_tests_properties(e2e_take_browser PROPERTIES
      LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK chromium
      ENVIRONMENT "MOGRA_BIN=$<TARGET_FILE:mogra>;MOGRA_BENCH_TAKES=$<TARGET_FILE:mogra_bench_takes>;E2E_OUT=${CMAKE_CURRENT_BINARY_DIR}/artefacts;NODE_TOOLS=${PROJECT_SOURCE_DIR}/tools")
  endif()
endif()
