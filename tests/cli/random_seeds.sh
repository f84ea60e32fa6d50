#!/usr/bin/env bash
# The robustness sweep through the program: the generator is deterministic (the same seed writes
# the same files), and scripts/studies/random_sweep (which runs 500 seeds by hand) meshes and
# checks seeds 21 and 22 end to end (no negative cell, watertight, no crossing edge, area error
# < 1e-10, no angle < 1 deg) and prints its summary. The first 20 seeds are meshed and held to
# the same criteria in one process by tests/mesher/test_random_sweep.cpp (one ctest entry per
# seed), which avoids writing 20 sets of mesh files and pictures.
# Usage: bash random_seeds.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
hymesh="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$hymesh" random-geometry --seed 3 -o "$work/a" > /dev/null
"$hymesh" random-geometry --seed 3 -o "$work/b" > /dev/null
diff -r "$work/a" "$work/b"
bash "$src/scripts/studies/random_sweep" "$hymesh" 21 22 "$work/sweep" | tee "$work/summary.txt"
grep -q "random sweep seeds 21..22: 2 of 2 meshes valid" "$work/summary.txt"
grep -q "worst min_angle_deg" "$work/summary.txt"
