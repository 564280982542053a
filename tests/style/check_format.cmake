# cmake -DCLANG_FORMAT=... -DSOURCE_DIR=... -P check_format.cmake: fails, naming the files and
# the first differences, when a source is not as clang-format writes it.
set(_sources "")
foreach(_dir bench cl_kernels host include tests)
  file(GLOB_RECURSE _found LIST_DIRECTORIES false
       ${SOURCE_DIR}/${_dir}/*.c ${SOURCE_DIR}/${_dir}/*.cpp ${SOURCE_DIR}/${_dir}/*.h
       ${SOURCE_DIR}/${_dir}/*.hpp ${SOURCE_DIR}/${_dir}/*.cl ${SOURCE_DIR}/${_dir}/*.clh)
  list(APPEND _sources ${_found})
endforeach()
list(LENGTH _sources _count)
if(_count LESS 50)
  message(FATAL_ERROR "style: only ${_count} sources found under ${SOURCE_DIR}: wrong folder?")
endif()
execute_process(COMMAND ${CLANG_FORMAT} --style=file --dry-run -Werror ${_sources}
                WORKING_DIRECTORY ${SOURCE_DIR} RESULT_VARIABLE _rc ERROR_VARIABLE _log)
if(NOT _rc EQUAL 0)
  string(SUBSTRING "${_log}" 0 4000 _head)
  message(FATAL_ERROR "style: not clang-formatted (run clang-format -i on the files named):\n${_head}")
endif()
message(STATUS "style: ${_count} sources are clang-formatted")
