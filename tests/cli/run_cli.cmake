# Runs one mogra command and checks its exit code and output (stdout and stderr together).
#   cmake -DCOMMAND="mogra|--db|x|takes" -DEXPECT_CODE=0 [-DEXPECT_MATCH=regex] [-DEXPECT_NO_MATCH=regex]
#         [-DSTDIN_FILE=path] -P run_cli.cmake
# Arguments are separated by '|' so that they survive CTest's own list handling.
string(REPLACE "|" ";" command "${COMMAND}")
if(DEFINED STDIN_FILE)
  execute_process(COMMAND ${command} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err
                  INPUT_FILE "${STDIN_FILE}")
else()
  execute_process(COMMAND ${command} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
endif()
set(all "${out}${err}")
if(NOT "${code}" STREQUAL "${EXPECT_CODE}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_CODE}\n--- output ---\n${all}")
endif()
if(DEFINED EXPECT_MATCH AND NOT all MATCHES "${EXPECT_MATCH}")
  message(FATAL_ERROR "output does not match '${EXPECT_MATCH}'\n--- output ---\n${all}")
endif()
if(DEFINED EXPECT_NO_MATCH AND all MATCHES "${EXPECT_NO_MATCH}")
  message(FATAL_ERROR "output matches '${EXPECT_NO_MATCH}' and must not\n--- output ---\n${all}")
endif()
message(STATUS "ok: exit ${code}")
