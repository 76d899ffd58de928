#!/usr/bin/env bash
# lodlab set-up on Debian 12: installs what is missing (Debian packages only), builds, and
#   bootstrap.sh run   runs the main job: the viewer on the bundled cow (with no display, a
#                      headless screenshot) after the paper's cow reference run (Fig. 17)
#   bootstrap.sh test  checks that every header, library and tool the build used comes from the
#                      packages below (scripts/check-deps.sh), runs the test suite (ctest
#                      prints its summary), then the same suite built
#                      with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/
#                      (LODLAB_SANITIZE=0 skips that second pass)
#   bootstrap.sh bench fetches the large meshes and runs `lodlab bench` (several minutes)
set -euo pipefail
mode=${1:-run}
here=$(cd "$(dirname "$0")/.." && pwd)
build=${LODLAB_BUILD_DIR:-$here/build}

packages=(cmake ninja-build g++ pkg-config python3 xvfb xauth libcli11-dev libgtest-dev libgmock-dev nlohmann-json3-dev libtinyobjloader-dev libtinygltf-dev
          libbenchmark-dev libmeshoptimizer-dev
          libglfw3-dev libglm-dev libimgui-dev python3-glad libstb-dev libegl-dev libosmesa6-dev
          libegl-mesa0 libgl1-mesa-dri)
[ "$mode" = bench ] && packages+=(gnuplot-nox gltfpack) # the plots; the peer in the textured table
# the real glTF clients the tests run (Khronos glTF-Validator; three.js's and Babylon.js's glTF
# loaders in a headless browser, driven by puppeteer-core; all from npm): node from Debian's nodejs, the
# browser Debian's chromium
packages+=(nodejs)
[ "$mode" = test ] && packages+=(chromium)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm comes with some builds of nodejs; Debian's own is the npm package
command -v npm >/dev/null 2>&1 || dpkg-query -W -f='${Status}' npm 2>/dev/null | grep -q "install ok installed" ||
  missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# CI builds with warnings as errors (LODLAB_WERROR=ON); elsewhere they are only shown.
werror=${LODLAB_WERROR:-$([ "${CI:-}" = true ] && echo ON || echo OFF)}
# npm packages at pinned versions, into the build (the glTF tests and the bench's peers need them;
# docs/development.md)
npm_dir=${LODLAB_NPM_DIR:-$build/npm}
npm_packages=(gltf-validator@2.0.0-dev.3.10 three@0.170.0 puppeteer-core@24.43.1 babylonjs@9.28.0
              babylonjs-loaders@9.28.0 gltfpack@1.3.0)
if [ "$mode" = test ] || [ "$mode" = bench ]; then
  npm_missing=()
  for p in "${npm_packages[@]}"; do
    name=${p%@*}
    grep -qs "\"version\": \"${p##*@}\"" "$npm_dir/node_modules/$name/package.json" || npm_missing+=("$p")
  done
  if [ ${#npm_missing[@]} -gt 0 ]; then
    mkdir -p "$npm_dir"
    npm install --prefix "$npm_dir" --save-exact --no-audit --no-fund --loglevel=error "${npm_missing[@]}" ||
      echo "npm: could not install ${npm_missing[*]} (is the npm registry reachable?); the glTF client tests will fail"
  fi
fi
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLODLAB_WERROR="$werror" \
  -DLODLAB_NPM_DIR="$npm_dir" >/dev/null
cmake --build "$build" -j "$(nproc)"

case "$mode" in
  run)
    out=$build/out
    mkdir -p "$out"
    # the paper's run (Fig. 17) as the paper reads it: no fold budget
    "$build/lodlab" simplify "$here/assets/cow.off" --percent 90 --fold-budget off -o "$out/cow_90.obj"
    echo "wrote $out/cow_90.obj (the paper's reading: --fold-budget off)"
    if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
      "$build/lodview" "$here/assets/cow.off"
    else
      "$build/lodview" --headless --mesh "$here/assets/cow.off" --method pvlod --percent 90 \
        --view angled-right --size 800x600 --out "$out/cow_pvlod_90.png"
    fi
    ;;
  test)
    bash "$here/scripts/check-deps.sh" "$build" "${packages[@]}"
    (cd "$build" && ctest --output-on-failure -j "$(nproc)")
    if [ "${LODLAB_SANITIZE:-1}" != 0 ]; then
      asan=${LODLAB_ASAN_BUILD_DIR:-$here/build-asan}
      echo "== the same suite under AddressSanitizer + UndefinedBehaviorSanitizer ($asan)"
      cmake -S "$here" -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLODLAB_SANITIZE=ON \
        -DLODLAB_BUILD_BENCH=OFF -DLODLAB_WERROR="$werror" -DLODLAB_NPM_DIR="$npm_dir" >/dev/null
      cmake --build "$asan" -j "$(nproc)"
      (cd "$asan" && UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j "$(nproc)")
    fi
    ;;
  bench)
    [ -f "$build/meshes/bunny.obj" ] && [ -d "$build/meshes/textured" ] || bash "$here/scripts/fetch-meshes.sh" "$build/meshes"
    "$build/lodlab" bench --out "$build/bench-results" "${@:2}"
    ;;
  *)
    echo "usage: $0 run|test|bench" >&2
    exit 2
    ;;
esac
