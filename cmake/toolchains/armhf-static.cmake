# Debian's armhf cross-compiler, fully static executables (run on the Khepera IV's Poky Linux
# without its libraries, and under qemu-arm on any host).
#   cmake -S . -B build-armhf -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/armhf-static.cmake \
#         -DCOOP_ROBOT_ONLY=ON
# Needs g++-arm-linux-gnueabihf and the armhf libsodium (dpkg --add-architecture armhf;
# apt-get install libsodium-dev:armhf): see tools/install-deps.sh.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)
# Debian multiarch: armhf libraries live in /usr/lib/arm-linux-gnueabihf.
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)

# The Khepera IV's Cortex-A8 (the same flags as K-Team's SDK).
set(CMAKE_C_FLAGS_INIT "-march=armv7-a -mfloat-abi=hard -mfpu=neon -mtune=cortex-a8")
# -Wno-psabi: silences GCC's notes about the GCC 7.1 ARM ABI change (nothing to act on).
set(CMAKE_CXX_FLAGS_INIT "-march=armv7-a -mfloat-abi=hard -mfpu=neon -mtune=cortex-a8 -Wno-psabi")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")

# Only armhf libraries and headers; host programs.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

# Lets CTest and gtest_discover_tests run the armhf test executables on an x86 host.
find_program(COOP_QEMU_ARM NAMES qemu-arm-static qemu-arm)
if(COOP_QEMU_ARM)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${COOP_QEMU_ARM})
endif()
