# Runs one command and checks its exit code and output, for the CLI tests:
#   cmake -DCOMMAND="exe|arg|..." -DEXPECT_RC=N [-DEXPECT_OUTPUT=regex]
#         [-DFORBID_OUTPUT=regex] [-DWORKING_DIRECTORY=dir] -P run_cli.cmake
# COMMAND separates its arguments with '|' (CTest's own lists would split at ';').
# EXPECT_OUTPUT must match stdout + stderr; FORBID_OUTPUT must not.
string(REPLACE "|" ";" _command "${COMMAND}")
if(NOT WORKING_DIRECTORY)
  set(WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
execute_process(COMMAND ${_command} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out
                ERROR_VARIABLE _out WORKING_DIRECTORY ${WORKING_DIRECTORY})
message("${_out}")
if(NOT "${_rc}" STREQUAL "${EXPECT_RC}")
  message(FATAL_ERROR "exit code ${_rc}, expected ${EXPECT_RC}: ${_command}")
endif()
if(DEFINED EXPECT_OUTPUT AND NOT _out MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "the output does not match '${EXPECT_OUTPUT}'")
endif()
if(DEFINED FORBID_OUTPUT AND _out MATCHES "${FORBID_OUTPUT}")
  message(FATAL_ERROR "the output matches '${FORBID_OUTPUT}', which it must not")
endif()
