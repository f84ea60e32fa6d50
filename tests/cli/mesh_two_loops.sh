#!/bin/bash
# A [[body]] file holding two loops separated by a blank line meshes as two bodies: the
# geometry has three loops (the outer circle and two bodies), the mesh is valid (hymesh quality
# exits 0) and its area is the circle's less both bodies' (one self-intersecting loop would
# not mesh, and a missing body would not be cut out).
set -euo pipefail
HYMESH="$1"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
/usr/bin/python3 - "$tmp/pair.dat" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("# two ellipses, one loop each\n")
    for cx in (0.0, 1.5):
        for k in range(64):
            t = 2 * math.pi * k / 64
            f.write(f"{cx + 0.5 + 0.5 * math.cos(t):.12f} {0.15 * math.sin(t):.12f}\n")
        f.write("\n")
PY
cat > "$tmp/case.toml" <<'TOML'
name = "pair"
[[body]]
file = "pair.dat"
first_height = 0.005
growth = 0.2
[outer]
type = "circle"
distance = 5.0
segments = 64
[mesh]
formats = ["h5"]
TOML
"$HYMESH" mesh "$tmp" -o "$tmp/out" > "$tmp/mesh.log"
"$HYMESH" quality "$tmp/out/mesh.h5" --json "$tmp/q.json" > "$tmp/quality.log" || {
  echo "hymesh quality: the mesh is not valid"; cat "$tmp/quality.log"; exit 1; }
/usr/bin/python3 - "$tmp/out/report.json" "$tmp/q.json" "$tmp/out/mesh.h5" <<'PY'
import json, math, sys
import h5py
import numpy as np
r = json.load(open(sys.argv[1]))
assert r["geometry"]["loops"] == 3, r["geometry"]
assert r["valid"], r["quality"]["valid"]
q = json.load(open(sys.argv[2]))
assert q["valid"]["ok"], q["valid"]
with h5py.File(sys.argv[3]) as f:
    p = f["mesh/points"][:]
    off = f["mesh/cell_offsets"][:]
    nodes = f["mesh/cell_nodes"][:]
area = 0.0
for c in range(len(off) - 1):
    x, y = p[nodes[off[c]:off[c + 1]]].T
    area += 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y)
# The polygons' areas: the outer circle's 64 sides, the ellipses' 64 sides each.
chord = 2.5  # the bodies' x-extent, 0 to 2.5
outer = 0.5 * 64 * (5.0 * chord) ** 2 * math.sin(2 * math.pi / 64)
body = 0.5 * 64 * 0.5 * 0.15 * math.sin(2 * math.pi / 64)
expected = outer - 2 * body
assert abs(area - expected) < 1e-9 * expected, (area, expected)
PY
echo ok
