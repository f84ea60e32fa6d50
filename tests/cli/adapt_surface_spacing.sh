#!/bin/bash
# hymesh adapt splits the body's segments where the solution's metric asks (adapt/surface_spacing.hpp):
# the adapted cycle's wall is the polygon it writes (every original point kept, the new ones on
# the original segments), its report records the split, and --surface-spacing geometry keeps the
# case's polygon. A bad --surface-spacing value is an error with exit 1 and no report.
# --first-height metric and --farfield-merge are recorded in the report with their factors and
# merged segments; a bad --first-height, or either of them with the geometry wall, is an error.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Few iterations: the meshes are what is tested, so a loop that ends with unconverged solves
# (exit 3) passes; any other failure does not.
adapt() { "$HYMESH" adapt "$@" || test $? -eq 3; }
adapt "$SRC/cases/naca0012" -o "$tmp/metric" --cycles 2 --iterations 30 --threads 1 \
  --no-pictures > "$tmp/metric.log"
grep -q "wall .* segments from 257" "$tmp/metric.log" || { cat "$tmp/metric.log"; exit 1; }
adapt "$SRC/cases/naca0012" -o "$tmp/geometry" --cycles 2 --iterations 30 --threads 1 \
  --no-pictures --surface-spacing geometry > /dev/null
if "$HYMESH" adapt "$SRC/cases/naca0012" -o "$tmp/bad" --cycles 1 --surface-spacing walls \
  > "$tmp/bad.log" 2>&1; then
  echo "bad --surface-spacing accepted"; exit 1
fi
grep -q "surface-spacing" "$tmp/bad.log" || { cat "$tmp/bad.log"; exit 1; }
test ! -e "$tmp/bad/report.json"
adapt "$SRC/cases/naca0012" -o "$tmp/lean" --cycles 2 --iterations 30 --threads 1 \
  --no-pictures --first-height metric --farfield-merge > /dev/null
# The uniform sequence ignores both, so the geometry wall is no conflict there.
adapt "$SRC/cases/naca0012_sharp" -o "$tmp/uniform" --uniform 1 --iterations 3 --threads 1 \
  --no-pictures --surface-spacing geometry > /dev/null
for bad in "--first-height wall" "--first-height metric --surface-spacing geometry" \
           "--farfield-merge --surface-spacing geometry"; do
  # shellcheck disable=SC2086
  if "$HYMESH" adapt "$SRC/cases/naca0012" -o "$tmp/bad2" --cycles 1 $bad > "$tmp/bad2.log" 2>&1; then
    echo "accepted: $bad"; exit 1
  fi
  grep -q -- "${bad%% *}" "$tmp/bad2.log" || { cat "$tmp/bad2.log"; exit 1; }
  test ! -e "$tmp/bad2/report.json"
done
/usr/bin/python3 - "$tmp" "$SRC/cases/naca0012/naca0012_blunt.dat" <<'PY'
import json, os, sys
import h5py
import numpy as np
tmp, original = sys.argv[1], sys.argv[2]
rep = json.load(open(os.path.join(tmp, "metric", "report.json")))
assert rep["surface_spacing"] == "metric", rep["surface_spacing"]
s = rep["cycles"][1]["surface_spacing"]
assert s["segments"] == 257 and s["unmeasured_segments"] == 0, s
assert s["pieces"] >= 257 and s["first_height"] == 1e-4, s
orig = np.loadtxt(original, comments="#")
split = np.loadtxt(os.path.join(tmp, "metric", "cycle-1", "geometry", "body_naca0012.dat"),
                   comments="#", usecols=(0, 1))
assert len(split) == s["pieces"], (len(split), s["pieces"])
# The original points in order, each once.
pos = [int(np.flatnonzero((split[:, 0] == p[0]) & (split[:, 1] == p[1]))[0]) for p in orig]
assert pos == sorted(pos) and pos[0] == 0, pos[:5]
# The cycle's mesh has that wall.
with h5py.File(os.path.join(tmp, "metric", "cycle-1", "mesh.h5")) as f:
    markers = [m.decode() for m in f["mesh/markers"][:]]
    b = f["mesh/boundary"][:]
    assert (b[:, 2] == markers.index("wall")).sum() == s["pieces"]
lean = json.load(open(os.path.join(tmp, "lean", "report.json")))
assert lean["adapt"]["first_height"] == "metric" and lean["adapt"]["farfield_merge"] is True, lean["adapt"]
ls = lean["cycles"][1]["surface_spacing"]
assert 1.0 <= ls["first_height_factor_min"] <= ls["first_height_factor_median"] <= ls["first_height_factor_max"], ls
assert ls["outer_segments"] == 128 and ls["outer_pieces"] >= 128 - ls["outer_merged"], ls
assert rep["adapt"]["first_height"] == "case" and rep["adapt"]["farfield_merge"] is False, rep["adapt"]
geo = json.load(open(os.path.join(tmp, "geometry", "report.json")))
assert geo["surface_spacing"] == "geometry" and "surface_spacing" not in geo["cycles"][1]
with h5py.File(os.path.join(tmp, "geometry", "cycle-1", "mesh.h5")) as f:
    markers = [m.decode() for m in f["mesh/markers"][:]]
    assert (f["mesh/boundary"][:, 2] == markers.index("wall")).sum() == 257
PY
echo ok
