cmake_minimum_required(VERSION 3.25)

# The version lives in include/banet/version.h only.
file(STRINGS include/banet/version.h _banet_version_lines REGEX "#define BANET_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_line IN LISTS _banet_version_lines)
  string(REGEX MATCH "BANET_VERSION_([A-Z]+) ([0-9]+)" _ "${_line}")
  set(_banet_version_${CMAKE_MATCH_1} ${CMAKE_MATCH_2})
endforeach()
project(banet_cl
  VERSION ${_banet_version_MAJOR}.${_banet_version_MINOR}.${_banet_version_PATCH}
  LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build libbanet as a shared library" OFF)
option(BANET_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BANET_BUILD_BENCH "Build the benchmarks" ON)
# banet_stereo and banet_eval need CLI11 and OpenCV; OFF leaves the library and banet_devices
# (a build for a phone: CMakePresets.json, docs/android.md).
option(BANET_BUILD_TOOLS "Build banet_stereo and banet_eval (CLI11, OpenCV)" ON)
option(BANET_SANITIZE "Build everything with -fsanitize=address,undefined" OFF)
option(BANET_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz.sh)" OFF)
# Android has no ICD loader to link against: the vendor's libOpenCL.so is opened at run time.
if(ANDROID)
  set(_banet_dlopen_default ON)
else()
  set(_banet_dlopen_default OFF)
endif()
option(BANET_OPENCL_DLOPEN
       "Load libOpenCL at run time (host/runtime/opencl_loader.cpp) instead of linking it"
       ${_banet_dlopen_default})

if(BANET_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every executable lands in build/bin, libraries in build/lib.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

set(CL_TARGET_OPENCL_VERSION 120)
if(BANET_OPENCL_DLOPEN)
  # Only the headers: nothing links libOpenCL (an Android NDK has none to link).
  find_path(BANET_OPENCL_INCLUDE_DIR CL/cl.h REQUIRED
            DOC "OpenCL headers (Debian: opencl-c-headers; Khronos OpenCL-Headers)")
  add_library(banet_opencl INTERFACE)
  target_include_directories(banet_opencl SYSTEM INTERFACE ${BANET_OPENCL_INCLUDE_DIR})
  target_link_libraries(banet_opencl INTERFACE ${CMAKE_DL_LIBS})
  set(BANET_OPENCL_TARGET banet_opencl)
else()
  find_package(OpenCL REQUIRED)
  set(BANET_OPENCL_TARGET OpenCL::OpenCL)
endif()
find_package(nlohmann_json 3.2 REQUIRED)  # header-only; the library's safetensors reader

set(BANET_WARNINGS -Wall -Wextra -Werror)
include(GNUInstallDirs)

# --- OpenCL kernels, embedded into the library at build time -------------------
file(GLOB BANET_KERNEL_FILES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/cl_kernels/*.cl ${CMAKE_SOURCE_DIR}/cl_kernels/*.clh)
set(BANET_EMBEDDED_KERNELS ${CMAKE_BINARY_DIR}/generated/embedded_kernels.cpp)
add_custom_command(
  OUTPUT ${BANET_EMBEDDED_KERNELS}
  COMMAND ${CMAKE_COMMAND} -DKERNEL_DIR=${CMAKE_SOURCE_DIR}/cl_kernels
          -DOUTPUT=${BANET_EMBEDDED_KERNELS} -P ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${BANET_KERNEL_FILES} ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding OpenCL kernels"
  VERBATIM)

# --- the library ----------------------------------------------------------------
file(GLOB_RECURSE BANET_HOST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_SOURCE_DIR}/host/runtime/*.cpp ${CMAKE_SOURCE_DIR}/host/tensor/*.cpp
     ${CMAKE_SOURCE_DIR}/host/ops/*.cpp ${CMAKE_SOURCE_DIR}/host/model/*.cpp
     ${CMAKE_SOURCE_DIR}/host/api/*.cpp)
add_library(banet ${BANET_HOST_SOURCES} ${BANET_EMBEDDED_KERNELS})
target_include_directories(banet
  PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_SOURCE_DIR})
# The public headers (include/banet/) need neither OpenCL nor these macros, so an installed
# libbanet exports only its include path; inside the tree banet_internal carries the rest.
set(BANET_INTERNAL_DEFINITIONS CL_TARGET_OPENCL_VERSION=120
                               BANET_VERSION_STRING="${PROJECT_VERSION}"
                               BANET_OPENCL_DLOPEN=$<BOOL:${BANET_OPENCL_DLOPEN}>)
target_compile_definitions(banet PRIVATE ${BANET_INTERNAL_DEFINITIONS})
if(BANET_OPENCL_DLOPEN)
  target_link_libraries(banet PRIVATE $<BUILD_INTERFACE:banet_opencl> ${CMAKE_DL_LIBS})
else()
  target_link_libraries(banet PRIVATE OpenCL::OpenCL ${CMAKE_DL_LIBS})
endif()
target_link_libraries(banet PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
target_compile_options(banet PRIVATE ${BANET_WARNINGS})
set_target_properties(banet PROPERTIES VERSION ${PROJECT_VERSION}
                                       SOVERSION ${PROJECT_VERSION_MAJOR})

# Internal (C++) interface for tools, tests and benches inside this tree.
add_library(banet_internal INTERFACE)
target_include_directories(banet_internal INTERFACE ${CMAKE_SOURCE_DIR})
target_compile_definitions(banet_internal INTERFACE ${BANET_INTERNAL_DEFINITIONS})
target_link_libraries(banet_internal INTERFACE banet ${BANET_OPENCL_TARGET})

add_executable(banet_devices host/tools/banet_devices.cpp)
target_link_libraries(banet_devices PRIVATE banet_internal)
target_compile_options(banet_devices PRIVATE ${BANET_WARNINGS})
if(BANET_SANITIZE)  # the ICDs' own start-up leaks are suppressed there (CliDevices tests)
  target_sources(banet_devices PRIVATE tests/sanitizer/sanitizer_defaults.cpp)
endif()

# --- the command-line grammar of banet_stereo, banet_eval and banet_bench (host/tools/cli/),
# on CLI11 (header-only; Debian: libcli11-dev) ----------------------------------------
if(BANET_BUILD_TOOLS OR BANET_BUILD_BENCH)
  find_package(CLI11 2.1 CONFIG REQUIRED)
  add_library(banet_command_line STATIC host/tools/cli/command_line.cpp)
  target_include_directories(banet_command_line PUBLIC ${CMAKE_SOURCE_DIR}/host/tools)
  target_link_libraries(banet_command_line PUBLIC CLI11::CLI11)
  target_compile_options(banet_command_line PRIVATE ${BANET_WARNINGS})
endif()

# --- banet_stereo: the command-line tool (public C API only; OpenCV reads and writes
# the pictures and never links into libbanet) -------------------------------------
if(BANET_BUILD_TOOLS)
  find_package(OpenCV QUIET COMPONENTS core imgcodecs imgproc)
endif()
if(NOT BANET_BUILD_TOOLS)
  set(BANET_BUILD_STEREO OFF)
  set(BANET_BUILD_EVAL OFF)
elseif(OpenCV_FOUND)
  set(BANET_BUILD_STEREO ON)
  file(GLOB BANET_STEREO_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/tools/stereo/*.cpp)
  add_library(banet_stereo_support STATIC ${BANET_STEREO_SOURCES})
  target_include_directories(banet_stereo_support PUBLIC ${CMAKE_SOURCE_DIR}/host/tools
                                                         ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(banet_stereo_support PUBLIC banet banet_command_line opencv_core
                                                    opencv_imgcodecs opencv_imgproc)
  target_compile_options(banet_stereo_support PRIVATE ${BANET_WARNINGS})
  # Where the tool looks for its default model: next to its install prefix, then here.
  file(RELATIVE_PATH BANET_DATA_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
       ${CMAKE_INSTALL_FULL_DATADIR}/banet)
  target_compile_definitions(banet_stereo_support PRIVATE
    BANET_SOURCE_DIR="${CMAKE_SOURCE_DIR}" BANET_DATA_FROM_BIN="${BANET_DATA_FROM_BIN}")

  add_executable(banet_stereo host/tools/banet_stereo.cpp)
  target_link_libraries(banet_stereo PRIVATE banet_stereo_support)
  target_compile_options(banet_stereo PRIVATE ${BANET_WARNINGS})
  if(BANET_SANITIZE)
    target_sources(banet_stereo PRIVATE tests/sanitizer/sanitizer_defaults.cpp)
  endif()

  # banet_eval: scores the network and an OpenCV StereoSGBM baseline against ground truth
  # (docs/eval.md). calib3d (StereoSGBM) links into this tool only.
  if(TARGET opencv_calib3d)
    set(BANET_BUILD_EVAL ON)
    file(GLOB BANET_EVAL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/host/tools/eval/*.cpp)
    add_library(banet_eval_support STATIC ${BANET_EVAL_SOURCES})
    target_link_libraries(banet_eval_support PUBLIC banet_stereo_support opencv_calib3d
                                                    nlohmann_json::nlohmann_json)
    target_compile_options(banet_eval_support PRIVATE ${BANET_WARNINGS})
    add_executable(banet_eval host/tools/banet_eval.cpp)
    target_link_libraries(banet_eval PRIVATE banet_eval_support)
    target_compile_options(banet_eval PRIVATE ${BANET_WARNINGS})
    if(BANET_SANITIZE)
      target_sources(banet_eval PRIVATE tests/sanitizer/sanitizer_defaults.cpp)
    endif()
  else()
    set(BANET_BUILD_EVAL OFF)
    message(WARNING "OpenCV calib3d not found: banet_eval is not built")
  endif()
else()
  set(BANET_BUILD_STEREO OFF)
  set(BANET_BUILD_EVAL OFF)
  message(WARNING "OpenCV (core, imgcodecs, imgproc) not found: banet_stereo is not built "
                  "(Debian: apt-get install libopencv-dev)")
endif()

include(cmake/install.cmake)

if(BANET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BANET_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(BANET_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_subdirectory(tests/fuzz)
elseif(BANET_FUZZ)
  message(WARNING "BANET_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
endif()
