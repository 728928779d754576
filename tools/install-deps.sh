#!/usr/bin/env bash
# Installs every Debian package coop-transport needs. Idempotent; run as root (or with sudo).
# python3-matplotlib draws the figures (tools/plots/coop_plots.py).
# chromium opens the HTML report in its test (tools/report-test.sh); slurmctld, slurmd,
# slurm-client and munge run a throwaway single-node Slurm for tools/slurm-test.sh (the packages'
# own daemons are not used: the test starts private ones in a temporary folder).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  libbox2d-dev libopencv-dev libeigen3-dev libyaml-cpp-dev libosmesa6-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
  libssl-dev libsodium-dev
  libsodium-dev:armhf
  libv4l-dev:armhf libjpeg-dev:armhf
  g++-arm-linux-gnueabihf qemu-user-static
  openssh-server openssh-client
  opencv-doc
  chromium
  python3-matplotlib
  slurmctld slurmd slurm-client munge
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# The armhf cross build (tools/cross-test.sh) links Debian's armhf libsodium (multiarch), and a
# static libkhepera.a needs libv4l2 and libjpeg as K-Team's programs link them.
need_armhf=0
dpkg --print-foreign-architectures | grep -qx armhf || need_armhf=1
if [ ${#missing[@]} -eq 0 ] && [ $need_armhf -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

# As root it installs directly; otherwise through sudo (a fresh container has root and no sudo).
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: run as root (no sudo on this machine)" >&2; exit 1; }
  SUDO=sudo
fi
[ $need_armhf -eq 0 ] || $SUDO dpkg --add-architecture armhf
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
