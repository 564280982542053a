# A project outside the tree that uses an installed BANet-CL through its CMake package
# (tests/cli/install_test.cmake configures it with CMAKE_PREFIX_PATH = the install prefix).
cmake_minimum_required(VERSION 3.16)
# CXX: a static libbanet is C++ inside, so the C program links with the C++ linker.
project(banet_consumer LANGUAGES C CXX)

find_package(banet 0.1 REQUIRED)

add_executable(banet_consumer_c consumer.c)
set_target_properties(banet_consumer_c PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
                                                  C_EXTENSIONS OFF)
target_compile_options(banet_consumer_c PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(banet_consumer_c PRIVATE banet::banet m)

add_executable(banet_consumer_cpp consumer.cpp)
set_target_properties(banet_consumer_cpp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_options(banet_consumer_cpp PRIVATE -Wall -Wextra -pedantic -Werror)
target_link_libraries(banet_consumer_cpp PRIVATE banet::banet)
