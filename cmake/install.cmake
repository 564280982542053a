# Install tree: libbanet, the public headers, the CMake package banet::banet, banet.pc,
# the tools and the data the tools look for (docs/cli.md, "Install layout").
include(CMakePackageConfigHelpers)

set(BANET_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/banet)
set(BANET_DATA_DIR ${CMAKE_INSTALL_DATADIR}/banet)

install(TARGETS banet EXPORT banetTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/include/banet DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "*.hpp")
install(EXPORT banetTargets NAMESPACE banet:: DESTINATION ${BANET_CMAKE_DIR})

# A static libbanet drags its private dependencies into the consumer's link; the
# BANET_OPENCL_DLOPEN build has no OpenCL among them (it opens libOpenCL at run time).
if(BANET_OPENCL_DLOPEN)
  set(_banet_pc_opencl "")
  set(_banet_find_opencl "")
else()
  set(_banet_pc_opencl "-lOpenCL ")
  set(_banet_find_opencl "find_dependency(OpenCL)")
endif()
set(_banet_pc_dl "")
if(CMAKE_DL_LIBS)
  set(_banet_pc_dl "-l${CMAKE_DL_LIBS} ")
endif()
if(BUILD_SHARED_LIBS)
  set(BANET_STATIC_DEPENDENCIES "")
  set(BANET_PC_LIBS "-L\${libdir} -lbanet")
  set(BANET_PC_LIBS_PRIVATE "${_banet_pc_opencl}${_banet_pc_dl}-lstdc++ -lm")
else()
  set(BANET_STATIC_DEPENDENCIES "${_banet_find_opencl}")
  set(BANET_PC_LIBS "-L\${libdir} -lbanet ${_banet_pc_opencl}${_banet_pc_dl}-lstdc++ -lm")
  set(BANET_PC_LIBS_PRIVATE "")
endif()
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/banetConfig.cmake.in
  ${CMAKE_BINARY_DIR}/banetConfig.cmake INSTALL_DESTINATION ${BANET_CMAKE_DIR})
# 0.x: a new minor version may change the ABI, so only the same minor version matches.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/banetConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/banetConfig.cmake ${CMAKE_BINARY_DIR}/banetConfigVersion.cmake
        DESTINATION ${BANET_CMAKE_DIR})

# banet.pc finds its prefix from its own place, so `cmake --install --prefix` anywhere works.
file(RELATIVE_PATH BANET_PC_PREFIX_FROM_PCDIR
     ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
string(REGEX REPLACE "/$" "" BANET_PC_PREFIX_FROM_PCDIR "${BANET_PC_PREFIX_FROM_PCDIR}")
configure_file(${CMAKE_SOURCE_DIR}/cmake/banet.pc.in ${CMAKE_BINARY_DIR}/banet.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/banet.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# Tools, found next to a shared libbanet through a relative RPATH.
file(RELATIVE_PATH _banet_lib_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(_banet_tools banet_devices)
if(BANET_BUILD_STEREO)
  list(APPEND _banet_tools banet_stereo)
endif()
if(BANET_BUILD_EVAL)
  list(APPEND _banet_tools banet_eval)
endif()
set_target_properties(${_banet_tools} PROPERTIES INSTALL_RPATH "$ORIGIN/${_banet_lib_from_bin}")
install(TARGETS ${_banet_tools} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The models banet_stereo picks by default: the shipped ones, and the untrained fixture
# weights it falls back to until trained weights ship (issue 5).
file(GLOB _banet_models ${CMAKE_SOURCE_DIR}/models/*.safetensors)
if(_banet_models)
  install(FILES ${_banet_models} DESTINATION ${BANET_DATA_DIR}/models)
endif()
install(FILES ${CMAKE_SOURCE_DIR}/tests/data/banet2d_fixture_weights.safetensors
        DESTINATION ${BANET_DATA_DIR}/fixture)
