#!/usr/bin/env bash
# CI: the installed package works from outside the source tree. Installs an existing build into
# a temporary prefix (`cmake --install`, nothing rebuilt), then configures and builds
# tests/install/consumer/ against it with find_package(coop) only, and runs its two programs:
# a Controller on the mock backend, and one 2-second trial of the installed Experiment A file;
# then the installed coop writes a time-lapse with the media module of the prefix.
#
#   tools/install-test.sh [BUILD_DIR]     (default build; built by tools/test.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
[ -f "$build/CMakeCache.txt" ] || { echo "install-test: $build is not a build folder" >&2; exit 2; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" ||
  { cat "$tmp/install.log" >&2; echo "install-test: FAIL: cmake --install" >&2; exit 1; }

# The consumer sees only the prefix (and the system), not this tree or its build.
cmake -S tests/install/consumer -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$tmp/configure.log" ||
  { cat "$tmp/configure.log" >&2; echo "install-test: FAIL: configure" >&2; exit 1; }
cmake --build "$tmp/consumer" -j "$(nproc)"

"$tmp/consumer/mock_controller"
# Run away from the source tree: the scenario and what it extends come from the prefix.
(cd "$tmp" && "$tmp/consumer/one_trial" "$prefix/share/coop/scenarios/exp_a.yaml")
# The installed coop finds its media module (coop_media.so, dlopened for pictures and videos)
# beside it in the prefix, not in the build tree.
# Exit 1 is the 2-s trial's timeout; 2 and above are errors.
rc=0
(cd "$tmp" && COOP_MEDIA_MODULE= LD_DEBUG=files LD_DEBUG_OUTPUT="$tmp/ld" "$prefix/bin/coop" run \
   "$prefix/share/coop/scenarios/exp_a.yaml" --trial 1 --set experiment.time_limit_s=2 \
   --timelapse --out "$tmp/media" >"$tmp/media.log" 2>&1) || rc=$?
[ "$rc" -le 1 ] ||
  { cat "$tmp/media.log" >&2; echo "install-test: FAIL: coop run --timelapse (exit $rc)" >&2; exit 1; }
[ -s "$tmp/media/exp_a_trial_1_timelapse.png" ] ||
  { echo "install-test: FAIL: the installed coop wrote no time-lapse" >&2; exit 1; }
grep -q "file=$prefix/.*coop_media.so" "$tmp"/ld.* ||
  { echo "install-test: FAIL: the installed coop did not load $prefix's coop_media.so" >&2; exit 1; }
echo "install-test: OK"
