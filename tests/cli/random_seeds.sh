#!/usr/bin/env bash
# 20 seeds of the random-geometry robustness sweep (scripts/random_sweep runs 500): every mesh is
# valid (no negative cell, watertight, no crossing edge, area error < 1e-10, no angle < 1 deg),
# and the generator is deterministic (the same seed writes the same files).
# Usage: bash random_seeds.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
hymesh="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$hymesh" random-geometry --seed 3 -o "$work/a" > /dev/null
"$hymesh" random-geometry --seed 3 -o "$work/b" > /dev/null
diff -r "$work/a" "$work/b"
bash "$src/scripts/random_sweep" "$hymesh" 1 20 "$work/sweep"
