#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (+ ASan/UBSan) in build-fuzz/ (a reader each, and the
# glTF scene read, simplified in place and written back) and runs each for
# ${1:-60} seconds, seeded with the bad-input corpus, the assets and a small .lodseq.
# Whatever crashes is copied to tests/data/fuzz-found/ (with the right extension), where the
# corpus test picks it up as a regression case; the script then exits 1.
set -euo pipefail
seconds=${1:-60}
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build-fuzz
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ missing (apt-get install clang)" >&2; exit 1; }
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLODLAB_FUZZ=ON \
  -DLODLAB_BUILD_TESTS=OFF -DLODLAB_BUILD_VIEWER=OFF -DLODLAB_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target fuzz_obj fuzz_off fuzz_ply fuzz_gltf fuzz_glb fuzz_scene fuzz_lodseq lodlab
found=$here/tests/data/fuzz-found
crashed=0
for format in ${LODLAB_FUZZ_TARGETS:-obj off ply gltf glb scene lodseq}; do
  corpus=$build/corpus/$format
  mkdir -p "$corpus" "$build/artifacts"
  cp "$here"/tests/data/bad/*."$format" "$corpus"/ 2>/dev/null || true
  cp "$here"/assets/*."$format" "$corpus"/ 2>/dev/null || true
  # the scene target reads both glTF encodings
  [ "$format" = scene ] && { cp "$here"/tests/data/bad/*.gltf "$here"/tests/data/bad/*.glb "$corpus"/ 2>/dev/null || true; }
  if [ "$format" = lodseq ] && [ ! -f "$corpus/seed.lodseq" ]; then
    "$build/lodlab" build "$here/tests/data/bad/ok_disconnected_pieces.obj" -o "$corpus/seed.lodseq" >/dev/null
  fi
  echo "== fuzz_$format for ${seconds}s"
  set +e
  ASAN_OPTIONS=detect_leaks=1 "$build/fuzz_$format" "$corpus" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=4096 -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/artifacts/$format-" \
    2>&1 | grep -E "^#[0-9]+.*DONE|stat::number_of_executed_units|ERROR|SUMMARY|Test unit written" || true
  set -e
  for a in "$build"/artifacts/"$format"-*; do
    [ -e "$a" ] || continue
    mkdir -p "$found"
    ext=$format
    [ "$format" = scene ] && ext=$(head -c 4 "$a" | grep -q glTF && echo glb || echo gltf)
    cp "$a" "$found/$(basename "$a").$ext"
    echo "fuzz_$format: $(basename "$a") -> tests/data/fuzz-found/"
    crashed=1
    rm "$a"
  done
done
[ "$crashed" = 0 ] && echo "fuzz.sh: no crash in ${seconds}s per target" || { echo "fuzz.sh: crashes found" >&2; exit 1; }
