# banet_tool_test(NAME LABEL label COMMAND cmd... [RC n] [OUTPUT regex] [FORBID regex]
#                 [NEEDS fixtures...] [GIVES fixtures...])
# A test that runs COMMAND (a list) in ${_work} of the calling CMakeLists.txt and expects exit
# code RC; OUTPUT / FORBID: regexes that stdout + stderr must / must not match; NEEDS / GIVES:
# CTest fixtures. run_cli.cmake runs it. Shared by tests/cli (banet_stereo) and tests/eval.
function(banet_tool_test name)
  cmake_parse_arguments(T "" "RC;OUTPUT;FORBID;LABEL" "COMMAND;NEEDS;GIVES" ${ARGN})
  list(JOIN T_COMMAND "|" _command)
  set(_args -DCOMMAND=${_command} -DEXPECT_RC=${T_RC} -DWORKING_DIRECTORY=${_work})
  if(DEFINED T_OUTPUT)
    list(APPEND _args -DEXPECT_OUTPUT=${T_OUTPUT})
  endif()
  if(DEFINED T_FORBID)
    list(APPEND _args -DFORBID_OUTPUT=${T_FORBID})
  endif()
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} ${_args} -P
                                ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/run_cli.cmake)
  set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} ENVIRONMENT "${BANET_TEST_ENV}"
    FIXTURES_REQUIRED "${T_NEEDS};${BANET_DEFAULT_PROGRAMS}")  # tests/CMakeLists.txt
  if(T_GIVES)
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP "${T_GIVES}")
  endif()
endfunction()
