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
rm -f "$img"/*.json
