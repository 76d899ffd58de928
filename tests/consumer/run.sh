#!/usr/bin/env bash
# Installs the build into a temporary prefix, then builds and runs tests/consumer against it,
# static and shared, and the installed lodview with its bundled cow; checks that README's
# library example is this consumer's main.cpp, so the README's code compiles and runs in CI.
#   run.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
for kind in OFF ON; do
  cmake -S "$src/tests/consumer" -B "$work/consumer-$kind" -G Ninja -DCMAKE_PREFIX_PATH="$work/prefix" \
    -DLODLAB_CONSUMER_SHARED=$kind >/dev/null
  cmake --build "$work/consumer-$kind" >/dev/null
  out=$(LD_LIBRARY_PATH="$work/prefix/lib" "$work/consumer-$kind/simplify_cow" \
    "$work/prefix/share/lodlab/assets/cow.off" "$work/cow_90.obj")
  echo "consumer (shared=$kind): $out"
  # The paper's reference run (Fig. 17): 2903 vertices, 90 % removed leaves 291 vertices.
  grep -Eq '^5804 -> 5[0-9]{2} triangles, mean error' <<<"$out" || { echo "FAIL: unexpected output"; exit 1; }
  [ "$(grep -c '^v ' "$work/cow_90.obj")" = 291 ] || { echo "FAIL: the written level does not have 291 vertices"; exit 1; }
done
# (ldd's output taken whole: grep -q would stop reading early, and pipefail would see ldd's SIGPIPE)
libs=$(ldd "$work/consumer-ON/simplify_cow")
grep -q 'liblodlab\.so' <<<"$libs" || { echo "FAIL: the shared consumer does not load liblodlab.so"; exit 1; }
libs=$(ldd "$work/consumer-OFF/simplify_cow")
if grep -q 'liblodlab\.so' <<<"$libs"; then echo "FAIL: the static consumer loads liblodlab.so"; exit 1; fi
version=$("$work/prefix/bin/lodlab" --version)
grep -Eq '^lodlab [0-9]+\.[0-9]+\.[0-9]+$' <<<"$version" || { echo "FAIL: lodlab --version printed '$version'"; exit 1; }
if [ -x "$work/prefix/bin/lodview" ]; then
  # No mesh named: the installed lodview finds the bundled cow beside itself, not in the checkout.
  (cd "$work" && "$work/prefix/bin/lodview" --headless --out "$work/cow.png" --json >"$work/cow.json")
  mesh=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["mesh"])' "$work/cow.json")
  [ "$mesh" = "$work/prefix/bin/../share/lodlab/assets/cow.off" ] ||
    { echo "FAIL: the installed lodview did not use its own cow:"; cat "$work/cow.json"; exit 1; }
  echo "installed lodview drew its bundled cow"
fi
# README's library example is main.cpp, verbatim.
python3 - "$src/README.md" "$src/tests/consumer/main.cpp" <<'PY'
import sys
readme, main = open(sys.argv[1]).read(), open(sys.argv[2]).read()
if "```cpp\n" + main + "```" not in readme:
    sys.exit("FAIL: README.md's C++ example is not tests/consumer/main.cpp")
print("README's example is tests/consumer/main.cpp")
PY
echo "install and consumer: ok"
