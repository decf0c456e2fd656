# End-to-end tests of the annotator and of the tactics board (drawn with the mouse and with the
# keyboard, synthesised, validated, edited) in headless Chromium (label e2e: not in the sanitizer
# pass).
# Each file builds its own database and server (tests/e2e/harness.mjs).
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  foreach(name IN ITEMS annotator annotator_keys annotator_timeline board)
    add_test(NAME e2e_${name} COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.e2e.mjs)
    set_tests_properties(e2e_${name} PROPERTIES
      LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON
      ENVIRONMENT "MOGRA_BIN=$<TARGET_FILE:mogra>;MOGRA_SAMPLES=${MOGRA_SAMPLES};E2E_OUT=${CMAKE_CURRENT_BINARY_DIR}/artefacts;NODE_TOOLS=${PROJECT_SOURCE_DIR}/tools")
  endforeach()
endif()
