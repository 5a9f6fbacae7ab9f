#!/usr/bin/env bash
# A C++ user's program on the installed libraries: a staging install of the dev component
# (DESTDIR: nothing outside the test's folder is written), then tests/install's program built
# out of tree with find_package(Anguilla) against it, and run: it solves REEL II's forward gait.
# Usage: consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
DESTDIR="$work/stage" cmake --install "$build" --component dev >/dev/null
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
stage="$work/stage$prefix"
[[ -f $(echo "$stage"/lib/*/cmake/Anguilla/AnguillaConfig.cmake) ]] ||
  { echo "FAIL: no AnguillaConfig.cmake under $stage/lib" >&2; exit 1; }
# Only the staging install may be found: not the build tree, not a system copy.
cmake -S "$src/tests/install" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$stage" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  -DAnguilla_DIR="$(dirname "$(echo "$stage"/lib/*/cmake/Anguilla/AnguillaConfig.cmake)")" >/dev/null
grep -q "$stage" "$work/consumer/CMakeCache.txt" || { echo "FAIL: Anguilla not found in the stage" >&2; exit 1; }
cmake --build "$work/consumer" >/dev/null
out=$("$work/consumer/forward_gait")
echo "$out"
[[ $out == "success 1 "* ]] || { echo "FAIL: the installed solver did not reach the target" >&2; exit 1; }
# The headers it compiled are the installed ones (the include path of the build names the stage).
grep -rq -- "$stage/include/anguilla" "$work/consumer/build.ninja" ||
  { echo "FAIL: the program was not compiled against the installed headers" >&2; exit 1; }
echo "ok: find_package(Anguilla) from a staging install builds and solves a forward gait"
