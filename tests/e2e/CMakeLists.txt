# End-to-end tests of the annotator in headless Chromium (label e2e: not in the sanitizer pass).
find_program(NODE_EXECUTABLE node)
if(NODE_EXECUTABLE)
  add_test(NAME e2e_annotator COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/annotator.e2e.mjs)
  set_tests_properties(e2e_annotator PROPERTIES
    LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL ON
    ENVIRONMENT "MOGRA_BIN=$<TARGET_FILE:mogra>;MOGRA_SAMPLES=${MOGRA_SAMPLES};E2E_OUT=${CMAKE_CURRENT_BINARY_DIR}/artefacts;NODE_TOOLS=${PROJECT_SOURCE_DIR}/tools")
endif()
# The tactics board: drawn with the mouse and with the keyboard, synthesised, validated, edited.
if(NODE_EXECUTABLE)
  add_test(NAME e2e_board COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/board.e2e.mjs)
  set_tests_properties(e2e_board PROPERTIES
    LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL ON
    ENVIRONMENT "MOGRA_BIN=$<TARGET_FILE:mogra>;MOGRA_SAMPLES=${MOGRA_SAMPLES};E2E_OUT=${CMAKE_CURRENT_BINARY_DIR}/artefacts;NODE_TOOLS=${PROJECT_SOURCE_DIR}/tools;SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
