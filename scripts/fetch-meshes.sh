#!/usr/bin/env bash
# Fetch the larger benchmark meshes from Debian packages into ${1:-build/meshes}.
# Only apt-get download + dpkg -x: nothing is installed.
set -euo pipefail
dest=${1:-build/meshes}
mkdir -p "$dest"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
( cd "$tmp" && apt-get download glmark2-data libcgal-demo assimp-testmodels >/dev/null )
for deb in "$tmp"/*.deb; do dpkg -x "$deb" "$tmp/x"; done
cp "$tmp/x/usr/share/glmark2/models/bunny.obj" "$dest/bunny.obj"
tar -xzf "$tmp/x/usr/share/doc/libcgal-dev/data.tar.gz" -C "$tmp" data/meshes/bunny00.off
cp "$tmp/data/meshes/bunny00.off" "$dest/bunny00.off"
# textured assets for the bench's table beside gltfpack (docs/attributes.md): glTF samples from
# assimp's test models (BSD-3-clause, as the package's copyright file gives them)
models="$tmp/x/usr/share/assimp/models/glTF2"
mkdir -p "$dest/textured/ClearCoatTest"
cp "$models"/ClearCoat-glTF/* "$dest/textured/ClearCoatTest/"
cp "$models/2CylinderEngine-glTF-Binary/2CylinderEngine.glb" "$dest/textured/"
echo "meshes in $dest: $(ls "$dest" | tr '\n' ' ')"
