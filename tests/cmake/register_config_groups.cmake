# Run after banet_tests is built (POST_BUILD, tests/CMakeLists.txt): registers the
# parameterised tests that run in every kernel configuration (Ops/*, Configs/*) as one
# CTest case per suite and configuration, e.g. Ops/Conv2dTest/f32_cb8_cpu, instead of one
# per test. A case then costs one process start, device set-up and sanitizer exit scan for
# its ~10 tests instead of one each, and the tests of a configuration that build the same
# programs (a golden at two sizes) build them once. --output-on-failure shows which test of
# a case failed; `banet_tests --gtest_filter=...` runs one alone.
#
# In: TEST_EXECUTABLE, EMULATOR (its words separated by |; may be empty), FILTER (gtest
#     filter of the tests to group), TEST_ENV (the tests' NAME=VALUE list), OUTPUT (the file
#     written).
string(REPLACE "|" ";" EMULATOR "${EMULATOR}")
execute_process(COMMAND ${EMULATOR} "${TEST_EXECUTABLE}" --gtest_list_tests
                        "--gtest_filter=${FILTER}"
                OUTPUT_VARIABLE listing RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${TEST_EXECUTABLE} --gtest_list_tests failed (${rc}): ${err}")
endif()

# KernelConfig::name() (host/runtime/kernel_config.cpp): precision, cb, then the options.
set(config_regex "f(32|16s|16e|16)_cb[0-9]+(_img)?(_mad|_fma)?_(cpu|gpu)(_direct|_wino)?")
string(REPLACE "\n" ";" lines "${listing}")
set(groups)
set(suite)
foreach(line IN LISTS lines)
  if(line MATCHES "^([^ #][^ ]*)\\.$")  # "Ops/Conv2dTest."
    set(suite "${CMAKE_MATCH_1}")
  elseif(line MATCHES "^  ([^ ]+)")     # "  MatchesNaiveReference/k3_s1_relu6_f32_cb8_cpu  # ..."
    set(test "${suite}.${CMAKE_MATCH_1}")
    string(REGEX MATCH "/(.*_)?(${config_regex})(_.*)?$" _ "${CMAKE_MATCH_1}")
    if(NOT CMAKE_MATCH_2)
      message(FATAL_ERROR "${test}: no kernel configuration in its name; group it by hand")
    endif()
    set(group "${suite}/${CMAKE_MATCH_2}")
    string(MAKE_C_IDENTIFIER "${group}" key)
    if(NOT DEFINED members_${key})
      list(APPEND groups "${group}")
      set(members_${key} "${test}")
    else()
      string(APPEND members_${key} ":${test}")
    endif()
  endif()
endforeach()
if(NOT groups)
  message(FATAL_ERROR "no test of ${TEST_EXECUTABLE} matches ${FILTER}")
endif()

set(text "# Written by tests/cmake/register_config_groups.cmake; do not edit.\n")
foreach(group IN LISTS groups)
  string(MAKE_C_IDENTIFIER "${group}" key)
  # The golden groups build a whole network's programs (30-120 s cold): they start first.
  set(cost 1)
  if(group MATCHES "^Configs/")
    set(cost 50)
  endif()
  set(env "${TEST_ENV}")
  string(APPEND text "add_test([=[${group}]=] ${EMULATOR} [=[${TEST_EXECUTABLE}]=] "
                     "[=[--gtest_filter=${members_${key}}]=])\n"
                     "set_tests_properties([=[${group}]=] PROPERTIES LABELS unit COST ${cost} "
                     "ENVIRONMENT [=[${env}]=])\n")
endforeach()
file(WRITE "${OUTPUT}" "${text}")
