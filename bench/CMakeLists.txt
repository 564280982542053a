file(GLOB BANET_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src IN LISTS BANET_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE banet_internal)
  target_compile_options(${name} PRIVATE ${BANET_WARNINGS})
endforeach()

# banet_bench has its own helpers (bench/banet_bench/), writes JSON, and draws --plot with
# OpenCV when it is found (OpenCV stays out of libbanet).
file(GLOB BANET_BENCH_TOOL_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/banet_bench/*.cpp)
target_sources(banet_bench PRIVATE ${BANET_BENCH_TOOL_SOURCES})
target_include_directories(banet_bench PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(banet_bench PRIVATE nlohmann_json::nlohmann_json banet_command_line)
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(OpenCV_FOUND)
  target_compile_definitions(banet_bench PRIVATE BANET_BENCH_HAVE_OPENCV)
  target_include_directories(banet_bench PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(banet_bench PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
endif()

# The smoke test (label bench) runs the bench at a tiny size and checks the JSON's fields.
if(BANET_BUILD_TESTS AND EXISTS ${CMAKE_SOURCE_DIR}/tests/bench/CMakeLists.txt)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/bench ${CMAKE_BINARY_DIR}/tests/bench)
endif()
