# Style.ClangFormat (label style): every C, C++ and OpenCL C source of the repository is as
# clang-format and the committed .clang-format would write it. scripts/setup-debian.sh
# installs clang-format; a machine without it skips the test rather than fail it.
find_program(BANET_CLANG_FORMAT NAMES clang-format clang-format-14)
if(NOT BANET_CLANG_FORMAT)
  message(STATUS "tests/style skipped: clang-format not found")
  return()
endif()
add_test(NAME Style.ClangFormat
         COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${BANET_CLANG_FORMAT}
                 -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_format.cmake)
set_tests_properties(Style.ClangFormat PROPERTIES LABELS style)
