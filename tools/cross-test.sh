#!/usr/bin/env bash
# Cross-builds the robot-side code (COOP_ROBOT_ONLY=ON) for armhf, statically, with the
# libkhepera test double, and runs the behaviour, platform (Khepera backend, net) and
# robot-file tests plus `coop-robot --help` under qemu-arm; then builds coop-robot against a
# mock SDK folder with K-Team's real layout (tools/test-sdk-layout.sh, in build-dir/sdk-layout).
# Usage: tools/cross-test.sh [build-dir]   (default build-armhf)
# COOP_CROSS_BUILD_ONLY=1: build only (tools/test-flash.sh uses this).
# GoogleTest for armhf is built from Debian's sources in /usr/src/googletest (once per build dir).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=$(realpath -m "${1:-build-armhf}")
jobs=${COOP_JOBS:-2}
toolchain=$root/cmake/toolchains/armhf-static.cmake
qemu=$(command -v qemu-arm-static || command -v qemu-arm || true)
[ -n "$qemu" ] || { echo "cross-test: qemu-arm-static not found (apt-get install qemu-user-static)" >&2; exit 1; }
start=$(date +%s)

gtest_prefix=$build/gtest-armhf
if [ ! -f "$gtest_prefix/lib/cmake/GTest/GTestConfig.cmake" ]; then
  echo "cross-test: building GoogleTest for armhf from /usr/src/googletest"
  cmake -S /usr/src/googletest -B "$build/gtest-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_TOOLCHAIN_FILE="$toolchain" -DCMAKE_INSTALL_PREFIX="$gtest_prefix" \
    -DBUILD_GMOCK=ON -DINSTALL_GTEST=ON >/dev/null
  cmake --build "$build/gtest-build" -j "$jobs" >/dev/null
  cmake --install "$build/gtest-build" >/dev/null
fi

cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_TOOLCHAIN_FILE="$toolchain" \
  -DCOOP_ROBOT_ONLY=ON -DCOOP_BUILD_TESTS=ON -DCOOP_WERROR=ON \
  -DGTest_DIR="$gtest_prefix/lib/cmake/GTest" >/dev/null
cmake --build "$build" -j "$jobs"
if [ "${COOP_CROSS_BUILD_ONLY:-0}" = 1 ]; then
  echo "cross-test: built $build (tests not run: COOP_CROSS_BUILD_ONLY=1)"
  exit 0
fi

robot=$build/tools/robot/coop-robot
file "$robot" | grep -q "ARM, EABI5" || { echo "cross-test: $robot is not an armhf binary" >&2; exit 1; }
file "$robot" | grep -q "statically linked" || { echo "cross-test: $robot is not static" >&2; exit 1; }
"$qemu" "$robot" --help | grep -q "usage: coop-robot"
echo "cross-test: coop-robot --help runs under $(basename "$qemu")"
# CTest runs each armhf test through CMAKE_CROSSCOMPILING_EMULATOR (qemu).
ctest --test-dir "$build" --output-on-failure -j "$jobs"
bash tools/test-sdk-layout.sh "$build/sdk-layout"
echo "cross-test: passed in $(( $(date +%s) - start )) s"
