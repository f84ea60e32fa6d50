#!/bin/bash
# ParaView as a client: a real solve of cases/step_m2 (meshed first: triangles, quads and
# polygons), then pvpython under xvfb-run opens its solution.vtu, solution.cgns, solution.xdmf and
# mesh.xdmf, checks cell counts and types against report.json and solution.h5 and the Mach and
# pressure ranges against solution.h5 (read here with h5py), and renders Mach to a PNG that it
# reads back (tests/support/paraview_check.py). It also opens `hymesh convert`'s CGNS file of the
# same case meshed with --form mixed (triangles and quads only: TRI_3 and QUAD_4 sections). Exit 77 (skipped) only when pvpython or xvfb-run
# is missing; scripts/setup installs both. Set HYMESH_KEEP_PNG=FILE to keep the picture.
# usage: bash paraview_client.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
hymesh=$1
src=$2
for tool in pvpython xvfb-run; do
  command -v "$tool" > /dev/null || { echo "SKIP: $tool not found (Debian python3-paraview, xvfb: scripts/setup)"; exit 77; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$hymesh" solve "$src/cases/step_m2" -o "$work/run" --threads 1 --no-plots > "$work/solve.log" 2>&1 || {
  echo "solve failed:"; cat "$work/solve.log"; exit 1; }
"$hymesh" mesh "$src/cases/step_m2" --form mixed -o "$work/mixed" > /dev/null
"$hymesh" convert "$work/mixed/mesh.h5" "$work/tri_quad.cgns" > /dev/null
for f in solution.vtu solution.cgns solution.h5 solution.xdmf mesh.xdmf report.json; do
  test -s "$work/run/$f" || { echo "missing $f"; ls "$work/run"; exit 1; }
done

/usr/bin/python3 - "$work/run" "$work/mixed/mesh.h5" "$work/expected.json" <<'PY'
import json, sys
import h5py
import numpy as np
run, mixed, out = sys.argv[1:4]
report = json.load(open(f"{run}/report.json"))
assert report["converged"], report


def counts(h5):
    sizes = np.diff(h5["mesh/cell_offsets"][:])
    return {"cells": len(sizes), "triangles": int(np.sum(sizes == 3)), "quads": int(np.sum(sizes == 4)),
            "polygons": int(np.sum(sizes > 4))}


with h5py.File(f"{run}/solution.h5") as f:
    expected = counts(f)
    mach, p = f["fields/mach"][:].ravel(), f["fields/p"][:].ravel()
assert expected["cells"] == report["cells"], (expected, report["cells"])
expected.update(mach=[float(mach.min()), float(mach.max())], p=[float(p.min()), float(p.max())])
assert expected["triangles"] and expected["quads"] and expected["polygons"], expected
with h5py.File(mixed) as f:
    tri_quad = counts(f)
assert tri_quad["triangles"] and tri_quad["quads"] and not tri_quad["polygons"], tri_quad
json.dump({"run": expected, "tri_quad": tri_quad}, open(out, "w"))
print("expected:", expected, tri_quad)
PY

# Debian's ParaView 5.11 under Xvfb now and then fails to open its render window ("bad X server
# connection", SIGABRT) on a server that is up: a sphere rendered 6 s after start failed so in 3
# of 12 runs here, with a fresh or a long-running Xvfb alike. That failure alone is tried again,
# at most twice; any other failure, or the same one three times, fails the test.
for attempt in 1 2 3; do
  rc=0
  timeout 300 xvfb-run -a -e "$work/xvfb.log" pvpython "$src/tests/support/paraview_check.py" "$work/run" \
    "$work/tri_quad.cgns" "$work/expected.json" "$work/mach.png" > "$work/pvpython.log" 2>&1 || rc=$?
  if [ $rc -eq 0 ]; then break; fi
  if [ $attempt -eq 3 ] || ! grep -q "bad X server connection" "$work/pvpython.log"; then
    echo "pvpython: exit $rc"; cat "$work/pvpython.log"; echo "the X server's log:"; cat "$work/xvfb.log"; exit 1
  fi
  echo "pvpython could not open its X display (attempt $attempt); trying again"
done
cat "$work/pvpython.log"
test -s "$work/mach.png"
if [ -n "${HYMESH_KEEP_PNG:-}" ]; then cp "$work/mach.png" "$HYMESH_KEEP_PNG"; fi
