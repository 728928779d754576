# K-Team's Khepera IV SDK (Yocto/Poky 1.8, arm-poky-linux-gnueabi-, GCC 4.9.2: C++14 at most),
# installed where K-Team's libkhepera 2.1 Makefiles expect it, /opt/poky/1.8. Source the SDK
# environment first, or give the sysroot and the compiler folder:
#   source /opt/poky/1.8/environment-setup-cortexa8hf-vfp-neon-poky-linux-gnueabi
#   cmake -S . -B build-poky -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/poky-khepera.cmake \
#         -DCOOP_ROBOT_ONLY=ON -DCOOP_BUILD_TESTS=OFF -DCOOP_LIBKHEPERA_DIR=$HOME/libkhepera-2.1
# POKY_SYSROOT (option or environment; default $SDKTARGETSYSROOT): the target sysroot.
# POKY_BIN (option or environment; default: PATH): folder with arm-poky-linux-gnueabi-g++.
# Libraries and headers are searched only in the sysroot; COOP_LIBKHEPERA_DIR is the exception
# (cmake/CoopLibkhepera.cmake): it may be anywhere. tools/test-sdk-layout.sh runs this file with
# a fake sysroot and Debian's armhf compiler behind wrappers; the real SDK is not in CI.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)

set(POKY_SYSROOT "$ENV{POKY_SYSROOT}" CACHE PATH "K-Team Poky 1.8 target sysroot")
if(NOT POKY_SYSROOT)
  set(POKY_SYSROOT "$ENV{SDKTARGETSYSROOT}" CACHE PATH "K-Team Poky 1.8 target sysroot" FORCE)
endif()
if(NOT POKY_SYSROOT OR NOT EXISTS "${POKY_SYSROOT}")
  message(FATAL_ERROR "poky-khepera: set POKY_SYSROOT (or source the SDK's environment-setup "
                      "script, which sets SDKTARGETSYSROOT); got '${POKY_SYSROOT}'")
endif()
set(POKY_BIN "$ENV{POKY_BIN}" CACHE PATH "folder with arm-poky-linux-gnueabi-g++ (empty: PATH)")
set(_poky_prefix arm-poky-linux-gnueabi-)
if(POKY_BIN)
  set(_poky_prefix "${POKY_BIN}/arm-poky-linux-gnueabi-")
endif()
# try_compile projects re-read this file: hand them the two settings.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES POKY_SYSROOT POKY_BIN)
set(CMAKE_C_COMPILER ${_poky_prefix}gcc)
set(CMAKE_CXX_COMPILER ${_poky_prefix}g++)

set(CMAKE_SYSROOT "${POKY_SYSROOT}")
set(_kh4_flags "-march=armv7-a -mfloat-abi=hard -mfpu=neon -mtune=cortex-a8")
set(CMAKE_C_FLAGS_INIT "${_kh4_flags}")
set(CMAKE_CXX_FLAGS_INIT "${_kh4_flags}")

set(CMAKE_FIND_ROOT_PATH "${POKY_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
