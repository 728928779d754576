#!/usr/bin/env bash
# Builds coop-robot against a mock libkhepera SDK folder laid out as K-Team's `make` leaves it,
#   libkhepera-2.1/build-khepera-3.18.18-custom/{include/khepera/, lib/libkhepera.{a,so,so.2.1}}
# made from the test double; its libkhepera.a leaves v4l2_ioctl, v4l2_mmap and jpeg_std_error
# unresolved like the real one, and its .so needs libv4l2 and libjpeg. Three builds:
#   1. armhf-static, folder outside any sysroot: libkhepera.a (not the .so beside it) plus
#      -lv4l2 -ljpeg; the result is static and runs under qemu-arm.
#   2. poky-khepera.cmake with a fake sysroot (SDKTARGETSYSROOT) and the folder inside it.
#   3. poky-khepera.cmake (POKY_SYSROOT) with the folder outside the sysroot.
# The "Poky" compiler is Debian's armhf GCC behind arm-poky-linux-gnueabi-* wrappers that drop
# --sysroot (the fake sysroot holds only what CMake must find there: libsodium, libkhepera).
# Usage: tools/test-sdk-layout.sh [work-dir]   (default build-sdk-layout)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$(realpath -m "${1:-build-sdk-layout}")
jobs=${COOP_JOBS:-2}
start=$(date +%s)
qemu=$(command -v qemu-arm-static || command -v qemu-arm || true)
cc=arm-linux-gnueabihf-g++
fail() { echo "test-sdk-layout: FAIL: $*" >&2; exit 1; }
[ -n "$qemu" ] || fail "qemu-arm-static not found"
mkdir -p "$work"

# --- the mock SDK -----------------------------------------------------------------------------
sdk=$work/libkhepera-2.1
kbuild=$sdk/build-khepera-3.18.18-custom
fake=$root/tests/khepera/fake_libkhepera
mkdir -p "$kbuild/include/khepera" "$kbuild/lib" "$work/obj"
cp "$fake/include/khepera/khepera.h" "$kbuild/include/khepera/"
flags=(-std=c++14 -O2 -fPIC -march=armv7-a -mfloat-abi=hard -mfpu=neon -Wno-psabi
  -DFAKE_LIBKHEPERA_SDK_DEPS -I"$fake/include")
$cc "${flags[@]}" -c "$fake/fake_libkhepera.cpp" -o "$work/obj/fake_libkhepera.o"
rm -f "$kbuild/lib/libkhepera.a"
arm-linux-gnueabihf-ar rcs "$kbuild/lib/libkhepera.a" "$work/obj/fake_libkhepera.o"
$cc -shared -Wl,-soname,libkhepera.so.2.1 -o "$kbuild/lib/libkhepera.so.2.1" \
  "$work/obj/fake_libkhepera.o" -lv4l2 -ljpeg -lpthread
ln -sf libkhepera.so.2.1 "$kbuild/lib/libkhepera.so"
for sym in v4l2_ioctl v4l2_mmap jpeg_std_error; do
  arm-linux-gnueabihf-nm "$kbuild/lib/libkhepera.a" | grep -q " U $sym$" ||
    fail "mock libkhepera.a does not leave $sym unresolved"
done
# Like the real one, the archive alone does not link.
printf 'extern "C" int kh4_init(int, char**);\nint main() { return kh4_init(0, 0); }\n' > "$work/obj/main.cpp"
if $cc -static "$work/obj/main.cpp" "$kbuild/lib/libkhepera.a" -lpthread -o "$work/obj/main" \
  2> "$work/obj/link.txt"; then
  fail "libkhepera.a linked without -lv4l2 -ljpeg"
fi
grep -q "v4l2_ioctl" "$work/obj/link.txt" || fail "the bare link failed for another reason"
echo "test-sdk-layout: mock SDK in $kbuild (bare static link fails on v4l2/jpeg as K-Team's)"

configure_and_build() {  # dir, extra cmake args...
  local dir=$1
  shift
  cmake -S "$root" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCOOP_ROBOT_ONLY=ON \
    -DCOOP_BUILD_TESTS=OFF -DCOOP_WERROR=ON "$@" > "$dir.configure.txt" 2>&1 ||
    { cat "$dir.configure.txt" >&2; fail "configure $dir"; }
  cmake --build "$dir" --target coop-robot -j "$jobs" > "$dir.build.txt" 2>&1 ||
    { tail -n 30 "$dir.build.txt" >&2; fail "build $dir"; }
}
cached() { sed -n "s/^$2:[A-Z]*=//p" "$1/CMakeCache.txt"; }

# --- 1. armhf-static, SDK folder outside any sysroot -----------------------------------------
b1=$work/armhf-static
configure_and_build "$b1" -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/armhf-static.cmake" \
  -DCOOP_LIBKHEPERA_DIR="$sdk"
[ "$(cached "$b1" COOP_LIBKHEPERA_LIBRARY)" = "$kbuild/lib/libkhepera.a" ] ||
  fail "armhf-static did not take libkhepera.a: $(cached "$b1" COOP_LIBKHEPERA_LIBRARY)"
robot=$b1/tools/robot/coop-robot
file "$robot" | grep -q "ARM, EABI5" || fail "$robot is not armhf"
file "$robot" | grep -q "statically linked" || fail "$robot is not static"
"$qemu" "$robot" --help | grep -q "Built with libkhepera 2.1 (K-Team)" ||
  fail "coop-robot --help does not name K-Team's libkhepera"
grep -qa "libkhepera TEST DOUBLE" "$robot" || fail "$robot lacks the test-double marker"
echo "test-sdk-layout: 1. armhf-static against $sdk: static coop-robot, runs under qemu"

# --- the fake Poky SDK: compiler wrappers and a sysroot ----------------------------------------
bin=$work/poky-bin
sysroot=$work/sysroot
mkdir -p "$bin" "$sysroot/usr/include" "$sysroot/usr/lib" "$sysroot/home/root"
for tool in gcc g++; do
  cat > "$bin/arm-poky-linux-gnueabi-$tool" <<WRAP
#!/bin/sh
# Debian's armhf $tool standing in for the SDK's; the fake sysroot has no libc: drop --sysroot.
for a in "\$@"; do
  shift
  case "\$a" in --sysroot=*) ;; *) set -- "\$@" "\$a" ;; esac
done
exec arm-linux-gnueabihf-$tool "\$@"
WRAP
  chmod +x "$bin/arm-poky-linux-gnueabi-$tool"
done
ln -sfn /usr/include/sodium "$sysroot/usr/include/sodium"
ln -sf /usr/include/sodium.h "$sysroot/usr/include/sodium.h"
ln -sf /usr/lib/arm-linux-gnueabihf/libsodium.so "$sysroot/usr/lib/libsodium.so"
rm -rf "$sysroot/home/root/libkhepera-2.1"
cp -a "$sdk" "$sysroot/home/root/"
poky=(-DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/poky-khepera.cmake" -DPOKY_BIN="$bin")

dynamic_robot() {  # build dir, expected libkhepera folder
  local robot=$1/tools/robot/coop-robot
  [ "$(cached "$1" COOP_LIBKHEPERA_INCLUDE)" = "$2/include" ] ||
    fail "$1 found khepera.h in '$(cached "$1" COOP_LIBKHEPERA_INCLUDE)'"
  file "$robot" | grep -q "ARM, EABI5" || fail "$robot is not armhf"
  file "$robot" | grep -q "dynamically linked" || fail "$robot is not dynamic"
  arm-linux-gnueabihf-readelf -d "$robot" | grep -q "libkhepera.so.2.1" ||
    fail "$robot does not need libkhepera.so.2.1"
}

# --- 2. Poky toolchain file, SDK folder inside the sysroot -------------------------------------
b2=$work/poky-inside
SDKTARGETSYSROOT=$sysroot configure_and_build "$b2" "${poky[@]}" \
  -DCOOP_LIBKHEPERA_DIR="$sysroot/home/root/libkhepera-2.1"
dynamic_robot "$b2" "$sysroot/home/root/libkhepera-2.1/build-khepera-3.18.18-custom"
echo "test-sdk-layout: 2. poky-khepera.cmake, SDK folder inside the sysroot: dynamic coop-robot"

# --- 3. Poky toolchain file, SDK folder outside the sysroot ------------------------------------
b3=$work/poky-outside
configure_and_build "$b3" "${poky[@]}" -DPOKY_SYSROOT="$sysroot" -DCOOP_LIBKHEPERA_DIR="$sdk"
dynamic_robot "$b3" "$kbuild"
echo "test-sdk-layout: 3. poky-khepera.cmake, SDK folder outside the sysroot: dynamic coop-robot"
echo "test-sdk-layout: passed in $(( $(date +%s) - start )) s"
