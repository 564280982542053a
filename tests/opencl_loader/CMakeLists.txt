# Where libbanet's OpenCL comes from (host/runtime/opencl_loader.cpp), label loader. In the
# BANET_OPENCL_DLOPEN build: no libOpenCL among the dynamic dependencies, the library named
# by BANET_OPENCL_LIBRARY is the one used, and a missing or foreign library is a clean
# device error naming what was tried. In the default build: the linked library is named.
include(${CMAKE_CURRENT_SOURCE_DIR}/../cli/tool_test.cmake)
set(_work ${CMAKE_CURRENT_BINARY_DIR})
set(_devices $<TARGET_FILE:banet_devices>)

if(NOT BANET_OPENCL_DLOPEN)
  banet_tool_test(OpenClLoader.NamesTheLinkedLibrary LABEL loader RC 0 COMMAND ${_devices}
    OUTPUT "OpenCL library: .*libOpenCL[^\n]* \\(linked at build time\\)")
  return()
endif()

# readelf -d of libbanet (when shared) and of the tools: no NEEDED libOpenCL.
set(_binaries $<TARGET_FILE:banet_devices>)
if(BUILD_SHARED_LIBS)
  list(APPEND _binaries $<TARGET_FILE:banet>)
endif()
if(BANET_BUILD_STEREO)
  list(APPEND _binaries $<TARGET_FILE:banet_stereo>)
endif()
list(JOIN _binaries "|" _binaries)
add_test(NAME OpenClLoader.NoLibOpenClDependency
  COMMAND ${CMAKE_COMMAND} -DREADELF=${CMAKE_READELF} -DBINARIES=${_binaries}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/no_opencl_dependency.cmake)
set_tests_properties(OpenClLoader.NoLibOpenClDependency PROPERTIES LABELS loader)

# The ICD loader's soname on Linux, chosen by name: it is the library used and reported.
banet_tool_test(OpenClLoader.ChosenLibraryIsUsed LABEL loader RC 0
  COMMAND ${CMAKE_COMMAND} -E env BANET_OPENCL_LIBRARY=libOpenCL.so.1 ${_devices}
  OUTPUT "OpenCL library: [^\n]*libOpenCL\\.so\\.1")
# Unset, the candidate list finds the ICD loader by itself.
banet_tool_test(OpenClLoader.CandidateListFindsTheLoader LABEL loader RC 0
  COMMAND ${CMAKE_COMMAND} -E env --unset=BANET_OPENCL_LIBRARY ${_devices}
  OUTPUT "OpenCL library: [^\n]*libOpenCL")
# A path that does not exist, and a library that is not OpenCL (the C maths library, on
# every Linux): the device exit code of the tools, the paths tried and why, and no crash.
banet_tool_test(OpenClLoader.MissingLibraryIsDeviceNotFound LABEL loader RC 5
  COMMAND ${CMAKE_COMMAND} -E env BANET_OPENCL_LIBRARY=/nonexistent/libOpenCL.so ${_devices}
  OUTPUT "no usable OpenCL library \\(tried /nonexistent/libOpenCL\\.so: [^)]*No such file")
banet_tool_test(OpenClLoader.ForeignLibraryIsDeviceNotFound LABEL loader RC 5
  COMMAND ${CMAKE_COMMAND} -E env BANET_OPENCL_LIBRARY=libm.so.6 ${_devices}
  OUTPUT "libm\\.so\\.6: opens but has no clGetPlatformIDs: not an OpenCL library")
if(BANET_BUILD_STEREO)
  # Through the C API: banet_create answers BANET_DEVICE_NOT_FOUND with the same message.
  # tests/cli's fixture cli_inputs exports the pair.
  set(_weights ${CMAKE_SOURCE_DIR}/tests/data/banet2d_fixture_weights.safetensors)
  set(_pair ${CMAKE_BINARY_DIR}/tests/cli/work)
  banet_tool_test(OpenClLoader.MissingLibraryThroughTheCApi LABEL loader RC 5 NEEDS cli_inputs
    COMMAND ${CMAKE_COMMAND} -E env BANET_OPENCL_LIBRARY=/nonexistent/libOpenCL.so
            $<TARGET_FILE:banet_stereo> --model ${_weights} --left ${_pair}/f64_left.png
            --right ${_pair}/f64_right.png --output ${CMAKE_CURRENT_BINARY_DIR}/never.pfm
    OUTPUT "BANET_DEVICE_NOT_FOUND: banet_create: no usable OpenCL library \\(tried /nonexistent")
endif()
