#!/usr/bin/env bash
# Regenerates docs/results.md, and the table in README.md between its results markers, from one
# run of `lodlab bench` (through bootstrap.sh bench: it builds, fetches the large meshes and runs
# the bench into build/bench-results). Options go to the bench, e.g. --no-10m.
#   bash scripts/results.sh [BENCH OPTIONS...]
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${LODLAB_BUILD_DIR:-$here/build}
bash "$here/scripts/bootstrap.sh" bench "$@"
python3 "$here/scripts/write-results.py" "$build/bench-results" "$here" "lodlab bench $*"
