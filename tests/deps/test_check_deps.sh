#!/usr/bin/env bash
# The test of scripts/check-deps.sh itself. It builds tests/deps/fixture, which uses
# tinyobjloader, and checks that the dependency check
#   1. fails, naming tiny_obj_loader.h and libtinyobjloader-dev, when the package is not
#      declared although it is installed (last round's leftover header);
#   2. passes once the package is declared;
#   3. fails on a header from outside the tree that no package owns.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
check="$here/../../scripts/check-deps.sh"
if ! dpkg-query -W -f='${Status}' libtinyobjloader-dev 2>/dev/null | grep -q "install ok installed"; then
    echo "libtinyobjloader-dev is not installed: bootstrap.sh installs it"
    exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cmake -S "$here/fixture" -B "$work/build" -G Ninja >/dev/null || fail "fixture does not configure"
cmake --build "$work/build" >/dev/null || fail "fixture does not build"

bash "$check" "$work/build" cmake ninja-build g++ >"$work/undeclared.txt" 2>&1
code=$?
cat "$work/undeclared.txt"
[ $code = 1 ] || fail "exit $code with libtinyobjloader-dev undeclared (expected 1)"
grep -q "/usr/include/tiny_obj_loader.h: from package libtinyobjloader-dev," "$work/undeclared.txt" ||
    fail "the header and its package are not named"
grep -q "libtinyobjloader.so.* from package libtinyobjloader2rc10" "$work/undeclared.txt" ||
    fail "the shared library the fixture loads is not named"

bash "$check" "$work/build" cmake ninja-build g++ libtinyobjloader-dev >"$work/declared.txt" 2>&1
code=$?
cat "$work/declared.txt"
[ $code = 0 ] || fail "exit $code with libtinyobjloader-dev declared (expected 0)"

mkdir -p "$work/opt/include"
echo "#pragma once" >"$work/opt/include/hand_installed.h"
cmake -S "$here/fixture" -B "$work/build2" -G Ninja -DFIXTURE_EXTRA_INCLUDE="$work/opt/include" >/dev/null &&
    cmake --build "$work/build2" >/dev/null || fail "fixture with the extra header does not build"
bash "$check" "$work/build2" cmake ninja-build g++ libtinyobjloader-dev >"$work/unowned.txt" 2>&1
code=$?
cat "$work/unowned.txt"
[ $code = 1 ] || fail "exit $code with a hand-installed header (expected 1)"
grep -q "hand_installed.h: not from any Debian package" "$work/unowned.txt" || fail "the unowned header is not named"
echo "check-deps: 3 of 3 cases behave"
