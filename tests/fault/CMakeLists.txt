# Tests that watch libbanet's OpenCL calls (tests/fault/): an executable whose own OpenCL
# entry points wrap the ICD loader's (cl_interposer.cpp), so each call can be failed on
# purpose (test_fault_sweep.cpp) and the objects and memory alive counted (test_soak.cpp).
# In the BANET_OPENCL_DLOPEN build the library looks its entry points up at run time, in the
# process's global scope first (host/runtime/opencl_loader.cpp): there the interposer is a
# shared library the executable links, whose exported entry points that lookup finds.
add_executable(banet_fault_tests test_fault_sweep.cpp test_soak.cpp test_cl_interop_calls.cpp)
if(BANET_OPENCL_DLOPEN)
  add_library(banet_cl_interposer SHARED cl_interposer.cpp)
  target_include_directories(banet_cl_interposer PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_definitions(banet_cl_interposer PRIVATE CL_TARGET_OPENCL_VERSION=120)
  target_link_libraries(banet_cl_interposer PRIVATE banet_opencl ${CMAKE_DL_LIBS})
  target_compile_options(banet_cl_interposer PRIVATE ${BANET_WARNINGS})
  target_link_libraries(banet_fault_tests PRIVATE banet_cl_interposer banet_opencl)
else()
  target_sources(banet_fault_tests PRIVATE cl_interposer.cpp)
endif()
target_compile_definitions(banet_fault_tests PRIVATE CL_TARGET_OPENCL_VERSION=120)
find_package(Threads REQUIRED)
target_link_libraries(banet_fault_tests PRIVATE banet_api_test_support GTest::gtest_main
                                                nlohmann_json::nlohmann_json Threads::Threads
                                                ${CMAKE_DL_LIBS})
target_compile_options(banet_fault_tests PRIVATE ${BANET_WARNINGS})
if(BANET_SANITIZE)
  target_sources(banet_fault_tests PRIVATE
                 ${CMAKE_CURRENT_SOURCE_DIR}/../sanitizer/sanitizer_defaults.cpp
                 ${CMAKE_CURRENT_SOURCE_DIR}/../api/asan_thread_defaults.cpp)  # contexts on threads
endif()
# Two of the three fault sweeps run in the sanitizer build only (scripts/test-sanitize.sh,
# which CI runs): what they check (a clean status, no object left alive, the right bits
# after) holds there too, and ASan and LSan check each error path's memory besides. The
# plain build keeps the buffer scenario; the images-with-cache and frames-in-flight ones
# took 171 s of the suite's cold run (2-core Xeon).
set(_fault_filter "*")
if(NOT BANET_SANITIZE)
  set(_fault_filter "-FaultSweep.ImagesWithTheKernelCacheAndProfiling:FaultSweep.FramesInFlight")
endif()
gtest_discover_tests(banet_fault_tests TEST_FILTER "${_fault_filter}"
  PROPERTIES ${BANET_DISCOVERED_TEST_PROPERTIES} LABELS fault TIMEOUT 1800
             COST 60  # 10-120 s each: started first, a cold parallel run ends sooner
  DISCOVERY_TIMEOUT 60)
