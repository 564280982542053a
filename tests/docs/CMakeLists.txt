# The C examples of docs/integration.md and docs/android.md (label docs): every ```c block
# that starts with "/* example: NAME */" becomes tests/docs/NAME.c in the build tree, is
# compiled as strict C99 against libbanet and run on the fixture weights. The pages are
# configure dependencies: an edit re-extracts them.
include(${CMAKE_CURRENT_SOURCE_DIR}/../cli/tool_test.cmake)  # exit code and output checked
set(_work ${CMAKE_CURRENT_BINARY_DIR})
set(_pages ${CMAKE_SOURCE_DIR}/docs/integration.md ${CMAKE_SOURCE_DIR}/docs/android.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_pages})
set(_rest "")
foreach(_page IN LISTS _pages)
  file(READ ${_page} _text)
  string(APPEND _rest "${_text}")
endforeach()
# The code holds semicolons, which CMake lists would split: walk the text with FIND and
# SUBSTRING instead, one block at a time, never making a list of it.
set(_names "")
while(TRUE)
  string(FIND "${_rest}" "```c\n/* example: " _start)
  if(_start EQUAL -1)
    break()
  endif()
  math(EXPR _start "${_start} + 5")  # past ```c and its newline
  string(SUBSTRING "${_rest}" ${_start} -1 _rest)
  string(FIND "${_rest}" "```" _end)
  string(SUBSTRING "${_rest}" 0 ${_end} _code)
  string(SUBSTRING "${_rest}" ${_end} -1 _rest)
  string(REGEX MATCH "^/\\* example: ([a-z_]+) \\*/" _ "${_code}")
  set(_name ${CMAKE_MATCH_1})
  if(NOT _name)
    message(FATAL_ERROR "docs: an example block without a name")
  endif()
  list(APPEND _names ${_name})
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/${_name}.c "${_code}")
  add_executable(doc_${_name} ${CMAKE_CURRENT_BINARY_DIR}/${_name}.c)
  set_target_properties(doc_${_name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                 C_EXTENSIONS OFF)
  target_link_libraries(doc_${_name} PRIVATE banet)
  if(_code MATCHES "banet_cl\\.h")  # calls OpenCL itself, as its application would
    if(NOT TARGET OpenCL::OpenCL)
      find_package(OpenCL REQUIRED)
    endif()
    target_link_libraries(doc_${_name} PRIVATE OpenCL::OpenCL)
    target_compile_definitions(doc_${_name} PRIVATE CL_TARGET_OPENCL_VERSION=120)
  endif()
  target_compile_options(doc_${_name} PRIVATE -Wall -Wextra -Werror -pedantic-errors)
  if(BANET_SANITIZE)
    target_sources(doc_${_name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/sanitizer/sanitizer_defaults.cpp)
  endif()
  banet_tool_test(DocsExample.${_name} LABEL docs RC 0 OUTPUT "disparity at the centre"
    COMMAND $<TARGET_FILE:doc_${_name}>
            ${CMAKE_SOURCE_DIR}/tests/data/banet2d_fixture_weights.safetensors)
endwhile()
if(NOT _names)
  message(FATAL_ERROR "docs/integration.md and docs/android.md have no C examples")
endif()
