# Tests of the public C API (include/banet/banet.h) and its C++ wrapper (banet.hpp): they
# link libbanet only; host/api/test_hooks.h is the one internal header they use (BUSY).
find_package(Threads REQUIRED)

# The helpers the API, interop and fault tests share (api_test_support.h), compiled once for
# the three programs.
add_library(banet_api_test_support STATIC api_test_support.cpp)
# Its include root and BANET_TEST_DATA_DIR are public: the programs that link it use both.
target_include_directories(banet_api_test_support PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(banet_api_test_support PUBLIC banet GTest::gtest
                                             nlohmann_json::nlohmann_json)
target_compile_definitions(banet_api_test_support PUBLIC
                           BANET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
target_compile_options(banet_api_test_support PRIVATE ${BANET_WARNINGS})

file(GLOB BANET_API_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_api_*.cpp)
add_executable(banet_api_tests ${BANET_API_TEST_SOURCES})
target_link_libraries(banet_api_tests PRIVATE banet_api_test_support GTest::gtest_main
                                              Threads::Threads)
target_compile_options(banet_api_tests PRIVATE ${BANET_WARNINGS})

# The header from C99, strict: a C program that runs a pair and gets every bad-input status.
add_executable(banet_api_c_check c_api_check.c)
set_target_properties(banet_api_c_check PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                   C_EXTENSIONS OFF)
target_link_libraries(banet_api_c_check PRIVATE banet)
target_compile_definitions(banet_api_c_check PRIVATE
                           BANET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
target_compile_options(banet_api_c_check PRIVATE -Wall -Wextra -Werror -pedantic-errors)

if(BANET_SANITIZE)
  foreach(target banet_api_tests banet_api_c_check)
    target_sources(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../sanitizer/sanitizer_defaults.cpp)
  endforeach()
  target_sources(banet_api_tests PRIVATE asan_thread_defaults.cpp)  # contexts on threads
endif()

gtest_discover_tests(banet_api_tests
  PROPERTIES ${BANET_DISCOVERED_TEST_PROPERTIES} LABELS api
  DISCOVERY_TIMEOUT 60)
# BANET_DEFAULT_PROGRAMS (tests/CMakeLists.txt): the golden pair through a default context,
# which builds every program of the network in the default configuration.
add_test(NAME DefaultPrograms.GoldenPair COMMAND banet_api_tests
         --gtest_filter=ApiCompute.DisparityMatchesTheGoldenFixture)
set_tests_properties(DefaultPrograms.GoldenPair PROPERTIES ENVIRONMENT "${BANET_TEST_ENV}"
  LABELS api FIXTURES_SETUP ${BANET_DEFAULT_PROGRAMS} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME ApiC99.RunsAPairAndGetsEveryBadInputStatus COMMAND banet_api_c_check)
set_tests_properties(ApiC99.RunsAPairAndGetsEveryBadInputStatus PROPERTIES
  ENVIRONMENT "${BANET_TEST_ENV}" LABELS api PASS_REGULAR_EXPRESSION "all checks passed"
  FIXTURES_REQUIRED ${BANET_DEFAULT_PROGRAMS})

# The application's own OpenCL objects (include/banet/banet_cl.h): this program calls OpenCL
# itself, so it links the ICD loader, also in the BANET_OPENCL_DLOPEN build (whose libbanet
# then finds OpenCL in the process, as it would in such an application).
if(NOT TARGET OpenCL::OpenCL)
  find_package(OpenCL QUIET)
endif()
if(TARGET OpenCL::OpenCL)
  add_executable(banet_api_cl_tests test_cl_interop.cpp)
  target_link_libraries(banet_api_cl_tests PRIVATE banet_api_test_support OpenCL::OpenCL
                                                   GTest::gtest_main)
  target_compile_definitions(banet_api_cl_tests PRIVATE CL_TARGET_OPENCL_VERSION=120)
  target_compile_options(banet_api_cl_tests PRIVATE ${BANET_WARNINGS})
  if(BANET_SANITIZE)
    target_sources(banet_api_cl_tests PRIVATE
                   ${CMAKE_CURRENT_SOURCE_DIR}/../sanitizer/sanitizer_defaults.cpp)
  endif()
  gtest_discover_tests(banet_api_cl_tests
    PROPERTIES ${BANET_DISCOVERED_TEST_PROPERTIES} LABELS api DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "tests/api: banet_api_cl_tests skipped (no OpenCL ICD loader to link)")
endif()
