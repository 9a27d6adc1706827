# CMake toolchain for an aarch64 (arm64) cross build with Debian 12's cross compiler
# (g++-aarch64-linux-gnu) against a sysroot of Debian's own arm64 packages: what
# scripts/test_arm64.sh builds (scripts/arm64_sysroot.sh makes the sysroot).
#   cmake -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain_aarch64.cmake -DEMBEDDED_STEREO_SYSROOT=DIR ...
# (or EMBEDDED_STEREO_SYSROOT in the environment). Headers, libraries and CMake packages
# (ROS, OpenCV, ...) come from the sysroot only; programs (python3 for catkin, gencpp and
# dynamic_reconfigure, verilator) are the build machine's own.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

if(NOT EMBEDDED_STEREO_SYSROOT)
  set(EMBEDDED_STEREO_SYSROOT "$ENV{EMBEDDED_STEREO_SYSROOT}")
endif()
if(NOT EMBEDDED_STEREO_SYSROOT OR NOT IS_DIRECTORY "${EMBEDDED_STEREO_SYSROOT}/usr/lib/aarch64-linux-gnu")
  message(FATAL_ERROR "toolchain_aarch64.cmake: EMBEDDED_STEREO_SYSROOT='${EMBEDDED_STEREO_SYSROOT}' "
                      "is not an arm64 sysroot (scripts/arm64_sysroot.sh makes one)")
endif()
# try_compile() projects see it too.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES EMBEDDED_STEREO_SYSROOT)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_SYSROOT "${EMBEDDED_STEREO_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH "${EMBEDDED_STEREO_SYSROOT}")
# catkin's devel space (message paths of this package): a path under a root is not re-rooted.
if(CATKIN_DEVEL_PREFIX)
  list(APPEND CMAKE_FIND_ROOT_PATH "${CATKIN_DEVEL_PREFIX}")
elseif(CMAKE_BINARY_DIR)
  list(APPEND CMAKE_FIND_ROOT_PATH "${CMAKE_BINARY_DIR}/devel")
endif()
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# Libraries that the sysroot's libraries need, for the linker (the sysroot is not installed:
# no ld.so.cache, so their DT_NEEDED entries are looked up on these paths).
set(_sysroot_lib "${EMBEDDED_STEREO_SYSROOT}/usr/lib/aarch64-linux-gnu")
foreach(kind EXE SHARED MODULE)
  set(CMAKE_${kind}_LINKER_FLAGS_INIT
      "-Wl,-rpath-link,${_sysroot_lib} -Wl,-rpath-link,${EMBEDDED_STEREO_SYSROOT}/lib/aarch64-linux-gnu")
endforeach()
# How the build's programs run here: qemu-user with the sysroot's loader and libraries (the
# FPGA tests start fpga_emulator through it, see cmake/core_libraries.cmake).
find_program(EMBEDDED_STEREO_QEMU qemu-aarch64)
if(EMBEDDED_STEREO_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${EMBEDDED_STEREO_QEMU};-L;${EMBEDDED_STEREO_SYSROOT}")
endif()
