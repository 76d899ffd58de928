#!/usr/bin/env bash
# scripts/check-includes.py on a copy of the tree: clean as it is, and failing on each of the
# defects it exists to catch (a module cycle in core, a back edge between stages, a cycle in app).
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fresh() {
  rm -rf "$work/t" && mkdir -p "$work/t/scripts"
  cp -r "$here/core" "$here/app" "$work/t/"
  cp "$here/scripts/check-includes.py" "$work/t/scripts/"
}
expect_fail() { # what, pattern
  if out=$(python3 "$work/t/scripts/check-includes.py" "$work/t"); then
    echo "FAIL: not caught: $1"; exit 1
  fi
  grep -q "$2" <<<"$out" || { echo "FAIL: $1: unexpected report:"; echo "$out"; exit 1; }
  echo "caught: $1"
}
fresh
python3 "$work/t/scripts/check-includes.py" "$work/t"
fresh; echo '#include "simplify/live_mesh.h"' >>"$work/t/core/simplify/classify.cpp"
expect_fail "classify includes the live mesh, which includes classify" "include cycle: .*classify"
fresh; echo '#include "lodlab/level_error.h"' >>"$work/t/core/sequence/sequence.cpp"
expect_fail "the sequence includes its level error, which includes the sequence" "include cycle: .*sequence"
fresh; echo '#include "lodlab/metro.h"' >>"$work/t/core/simplify/legality.h"
expect_fail "legality includes Metro" "stage simplify) includes lodlab/metro.h (stage eval): a back edge"
fresh; echo '#include "lodview/renderer.h"' >>"$work/t/app/boundary_tracker.h"
expect_fail "a cycle between two files of app/" "include cycle: app/"
echo "check-includes catches every defect"
