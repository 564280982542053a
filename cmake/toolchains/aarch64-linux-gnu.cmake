# Cross-compiles for 64-bit Arm Linux with Debian's g++-aarch64-linux-gnu against a sysroot
# of Debian's arm64 packages (scripts/test-aarch64.sh makes one with apt-get download +
# dpkg-deb -x, without installing anything of arm64 on the host).
# Usage: cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake
#              -DBANET_AARCH64_SYSROOT=/path/to/sysroot ...
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

if(NOT BANET_AARCH64_SYSROOT AND DEFINED ENV{BANET_AARCH64_SYSROOT})
  set(BANET_AARCH64_SYSROOT "$ENV{BANET_AARCH64_SYSROOT}")
endif()
if(NOT BANET_AARCH64_SYSROOT)
  message(FATAL_ERROR "aarch64 toolchain: set BANET_AARCH64_SYSROOT to an arm64 sysroot")
endif()
# try_compile projects see only what is listed here.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES BANET_AARCH64_SYSROOT)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_SYSROOT "${BANET_AARCH64_SYSROOT}")
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# Libraries, headers and CMake packages come from the sysroot only; programs from the host.
set(CMAKE_FIND_ROOT_PATH "${BANET_AARCH64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Test discovery (gtest_discover_tests) and ctest run the arm64 programs through qemu-user.
find_program(BANET_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
if(BANET_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${BANET_QEMU_AARCH64};-L;${BANET_AARCH64_SYSROOT}")
endif()
