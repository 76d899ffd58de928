#!/usr/bin/env bash
# Regenerates the pictures docs/ shows that are not the bench's: headless captures of lodview
# (needs a built tree: bash scripts/bootstrap.sh run).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${LODLAB_BUILD_DIR:-$here/build}
img=$here/docs/images
# README's picture: the Stanford bunny at full resolution and with 95 % of its vertices removed
# by PVLOD (Ng & Wong) and by QEM, from two of the paper's Fig. 14 views.
"$build/lodview" --headless --mesh "$here/assets/stanford_bunny.obj" --compare pvlod,qem \
  --views angled-right,right --percent 95 --size 320x240 --out "$img/bunny_lod.png"
# docs/viewer.md: the paper's Fig. 14 on the cow, every method at 95 %.
"$build/lodview" --headless --mesh "$here/assets/cow.off" --compare fmlod,melod,fmslod,dclod,tclod,vollod,pvlod,qem \
  --views all --percent 95 --size 200x150 --out "$img/fig14_cow.png"
# docs/attributes.md: the textured spider (4 materials, UV seams) at full resolution and with
# 60 % of its vertices removed by PVLOD and by QEM, seams kept.
"$build/lodview" --headless --mesh "$here/assets/spider.obj" --compare pvlod,qem \
  --views angled-right,left --percent 60 --size 320x240 --out "$img/spider_textured.png"
# docs/formats.md: a glTF scene kept whole (assimp-testmodels' 2CylinderEngine: 29 meshes
# drawn by 67 of its 82 nodes), as lodlab simplify --percent 50 writes it.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
( cd "$tmp" && apt-get download assimp-testmodels >/dev/null && dpkg -x assimp-testmodels_*.deb x )
engine=$tmp/x/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
"$build/lodview" --headless --mesh "$engine" --percent 0 --view angled-right --size 400x300 \
  --out "$img/engine_full.png"
"$build/lodlab" simplify "$engine" --percent 50 -o "$tmp/engine_50.glb" >/dev/null
"$build/lodview" --headless --mesh "$tmp/engine_50.glb" --percent 0 --view angled-right --size 400x300 \
  --out "$img/engine_scene_50.png"
# docs/formats.md: a textured glTF with UV seams and 27 meshes (ClearCoatTest) through lodlab
# build and extract, the scene kept (lodlab's default: QEM with the attribute quadric).
coat=$tmp/x/usr/share/assimp/models/glTF2/ClearCoat-glTF/ClearCoatTest.gltf
"$build/lodview" --headless --mesh "$coat" --percent 0 --view angled-right --size 400x300 --out "$img/clearcoat_full.png"
"$build/lodlab" build "$coat" -o "$tmp/coat.lodseq" --methods qem --measure-samples 0 >/dev/null 2>&1
"$build/lodlab" extract "$tmp/coat.lodseq" --percent 75 -o "$tmp/coat_75.glb" >/dev/null
"$build/lodview" --headless --mesh "$tmp/coat_75.glb" --percent 0 --view angled-right --size 400x300 \
  --out "$img/clearcoat_extract_75.png"
# docs/formats.md: the spider's LOD chain as lodlab export writes it (--split: one file a level).
"$build/lodlab" export "$here/assets/spider.obj" --levels 100,50,25 --split -o "$tmp/spider_chain.glb" >/dev/null
for k in 1 2; do
  "$build/lodview" --headless --mesh "$tmp/spider_chain_lod$k.glb" --percent 0 --view angled-right --size 320x240 \
    --out "$img/spider_chain_lod$k.png"
done
rm -f "$img"/*.json
