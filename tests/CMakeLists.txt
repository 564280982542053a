find_package(GTest REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # the naive CPU references
include(GoogleTest)

# Naive CPU references (plain loops / Eigen), independent of the OpenCL code paths.
file(GLOB BANET_REFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(banet_test_support STATIC ${BANET_REFERENCE_SOURCES})
target_link_libraries(banet_test_support PUBLIC banet_internal Eigen3::Eigen GTest::gtest)
target_compile_options(banet_test_support PRIVATE ${BANET_WARNINGS})

# The test programs themselves are glue between GoogleTest, the library and the references
# above: the library and the references keep the build type's optimisation, the tests'
# own files are built with -Og in Release builds, which halves their compile time (a
# third of a clean build) and changes no measured run time (the kernels are the library's).
add_compile_options($<$<CONFIG:Release>:-Og>)

# One executable for all the unit tests. Every TEST is its own CTest case, except those run
# in every kernel configuration (Ops/*, Configs/*): one case per suite and configuration.
file(GLOB BANET_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/runtime/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/ops/test_*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/model/test_*.cpp)
add_executable(banet_tests ${BANET_TEST_SOURCES})
target_link_libraries(banet_tests PRIVATE banet_test_support GTest::gtest_main
                                          nlohmann_json::nlohmann_json)
target_compile_definitions(banet_tests PRIVATE
                           BANET_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_compile_options(banet_tests PRIVATE ${BANET_WARNINGS})
# GoogleTest's header and the tests' support header parsed once per program, not per file:
# banet_tests' objects 125 -> 78-88 CPU-s (g++ -Og, 2-core Xeon). The smaller test programs
# gained nothing (the header costs what it saves there).
target_precompile_headers(banet_tests PRIVATE <gtest/gtest.h>
                          ${CMAKE_SOURCE_DIR}/tests/support/test_support.h)
if(BANET_SANITIZE)
  target_sources(banet_tests PRIVATE sanitizer/sanitizer_defaults.cpp)
endif()

# PoCL's kernel cache lives in the build tree, so tests never write to $HOME.
set(BANET_POCL_CACHE_DIR ${CMAKE_BINARY_DIR}/pocl-cache CACHE PATH
    "PoCL kernel cache the tests use (inside the build tree by default)")
# PoCL compiles a kernel's work-group function for every local size it meets, and a
# generic one again when a program's binary is asked for (BANet-CL's kernel cache): with
# POCL_WORK_GROUP_SPECIALIZATION=0 each kernel gets the generic one only, which every
# launch shape, configuration and cache test then shares. A golden's three sizes in
# f16e_cb4_img_gpu took 144 s with PoCL's default, 58 s without; banet_stereo's first run
# with --cache-dir 81 s against 54 s (2-core Xeon, cold caches). It is PoCL's code
# generation, not ours; the tools and the bench, run by hand, keep PoCL's default.
set(_pocl_cache "POCL_CACHE_DIR=${BANET_POCL_CACHE_DIR}")
set(_pocl_generic_work_groups "POCL_WORK_GROUP_SPECIALIZATION=0")
set(BANET_TEST_ENV "${_pocl_cache}" "${_pocl_generic_work_groups}")
set(BANET_TEST_ENV "${BANET_TEST_ENV}" PARENT_SCOPE)  # bench/ registers tests/bench later
# The same for gtest_discover_tests, whose PROPERTIES reach the tests through a script that
# splits every list: given BANET_TEST_ENV, its tests got the first entry only. One value per
# property survives.
string(REPLACE "=" "=set:" _pocl_generic_work_groups_set "${_pocl_generic_work_groups}")
# The network's programs in the default configuration (a C API context with default options
# on the default device) are built by one test first, DefaultPrograms.GoldenPair
# (tests/api/), and the tests that build contexts wait for it (FIXTURES_REQUIRED; ctest -R
# adds it by itself). Started side by side on a cold PoCL cache, they each built the same
# programs: 37 such tests took 688 s of test time in a cold ctest -j2 run and 491 s one at a
# time (2-core Xeon, 2026-12-21). The fixture's name:
set(BANET_DEFAULT_PROGRAMS banet_default_programs)
set(BANET_DEFAULT_PROGRAMS "${BANET_DEFAULT_PROGRAMS}" PARENT_SCOPE)
set(BANET_DISCOVERED_TEST_PROPERTIES ENVIRONMENT "${_pocl_cache}"
    ENVIRONMENT_MODIFICATION "${_pocl_generic_work_groups_set}"
    FIXTURES_REQUIRED ${BANET_DEFAULT_PROGRAMS})
set(BANET_DISCOVERED_TEST_PROPERTIES "${BANET_DISCOVERED_TEST_PROPERTIES}" PARENT_SCOPE)

set(_grouped "Ops/*:Configs/*")
gtest_discover_tests(banet_tests TEST_FILTER "-${_grouped}"
  PROPERTIES ${BANET_DISCOVERED_TEST_PROPERTIES} LABELS unit
  DISCOVERY_TIMEOUT 60)
# The operator tests run every case in nine of the ten kernel configurations (mad: below),
# each configuration on one driver. Where rusticl is installed (tests/rusticl/, label
# rusticl), four of them run there, on the GPU-like driver: f32_cb4_gpu, f32_cb4_img_gpu,
# f16e_cb4_img_gpu and f16s_cb8_cpu; PoCL runs the other five here (without rusticl, all
# nine). The golden groups run the whole network in f32_cb4_img_gpu on PoCL as well.
set(BANET_RUSTICL_ONLY_CONFIGS f32_cb4_gpu f32_cb4_img_gpu f16e_cb4_img_gpu f16s_cb8_cpu)
# mad() for fma() (f32_cb8_mad_cpu) is one macro, MAD_RAW in cl_kernels/common.clh, that no
# index or store depends on: the golden group Configs/Banet2dGoldenLayouts/f32_cb8_mad_cpu
# runs every BANet-2D kernel with it, and the operator groups leave it out (76 test-s).
set(_default_device_groups "${_grouped}:-Ops/*_mad_cpu*")
if(NOT BANET_SANITIZE AND NOT CMAKE_CROSSCOMPILING)  # where tests/rusticl registers its label
  find_file(BANET_RUSTICL_ICD rusticl.icd PATHS $ENV{OCL_ICD_VENDORS} /etc/OpenCL/vendors
            NO_DEFAULT_PATH)
  if(BANET_RUSTICL_ICD)
    foreach(config IN LISTS BANET_RUSTICL_ONLY_CONFIGS)
      string(APPEND _default_device_groups ":Ops/*${config}*")
    endforeach()
  endif()
endif()
set(_groups_file ${CMAKE_CURRENT_BINARY_DIR}/banet_tests_config_groups.cmake)
string(REPLACE ";" "|" _emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")  # a list, as one argument
add_custom_command(TARGET banet_tests POST_BUILD
  COMMAND ${CMAKE_COMMAND} -D "TEST_EXECUTABLE=$<TARGET_FILE:banet_tests>"
          -D "EMULATOR=${_emulator}" -D "FILTER=${_default_device_groups}"
          -D "TEST_ENV=${BANET_TEST_ENV}" -D "OUTPUT=${_groups_file}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/register_config_groups.cmake
  BYPRODUCTS ${_groups_file} VERBATIM)
# An edit of the script relinks banet_tests, so POST_BUILD writes the groups again.
set_property(TARGET banet_tests APPEND PROPERTY LINK_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/cmake/register_config_groups.cmake)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_groups_file})

add_test(NAME banet_devices.lists_a_device COMMAND banet_devices)
set_tests_properties(banet_devices.lists_a_device PROPERTIES
  ENVIRONMENT "${BANET_TEST_ENV}" PASS_REGULAR_EXPRESSION "compute units" LABELS tools)

# The C API tests (tests/api/), the command-line tool tests (tests/cli/), banet_eval's
# (tests/eval/), the offline fp16 kernel checks (tests/kernels/, label fp16_offline) and the
# runs on other OpenCL implementations (tests/oclgrind/, label oclgrind; tests/rusticl/,
# label rusticl) and the clang-format check (tests/style/, label style) have their own lists.
foreach(dir api cli docs eval fault kernels oclgrind opencl_loader rusticl style)
  # Oclgrind and rusticl are the host's: they cannot run a cross-compiled program.
  if(CMAKE_CROSSCOMPILING AND dir MATCHES "^(oclgrind|rusticl)$")
    message(STATUS "cross-compiling: the ${dir} tests (label ${dir}) are not registered")
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
