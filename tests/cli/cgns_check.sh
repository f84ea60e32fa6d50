#!/bin/bash
# CGNS's own checker (cgnscheck, Debian cgns-convert) on what hymesh writes: a triangle/quad mesh
# (TRI_3, QUAD_4, BAR_2 sections), a polygon mesh (NGON_n sections, BCs by vertex) and a solve's
# solution.cgns (FlowSolution), and the SU2 NACA0012 mesh (triangles only) converted, must give no
# error and one warning only: that the "region" array has no SIDS name (the coordinates and the
# SIDS quantities carry their dimensional exponents, Mach its DataClass).
# usage: bash cgns_check.sh HYMESH_BINARY SOURCE_DIR
set -euo pipefail
hymesh=$1
src=$2
command -v cgnscheck > /dev/null || { echo "FAIL: cgnscheck not found (Debian cgns-convert; scripts/setup)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$hymesh" mesh "$src/cases/step_m2" --form mixed -o "$work/mixed" > /dev/null
"$hymesh" convert "$work/mixed/mesh.h5" "$work/tri_quad.cgns" > /dev/null
"$hymesh" mesh "$src/cases/step_m2" -o "$work/polygon" > /dev/null
"$hymesh" convert "$work/polygon/mesh.h5" "$work/polygon.cgns" > /dev/null
"$hymesh" convert "$src/tests/data/mesh_NACA0012_inv.su2" "$work/naca.cgns" > /dev/null
"$hymesh" solve "$src/cases/step_m2" --mesh "$work/polygon/mesh.h5" -o "$work/run" --iterations 2 --threads 1 \
  --no-plots > /dev/null 2>&1 || test $? -eq 3
for f in "$work/tri_quad.cgns" "$work/polygon.cgns" "$work/naca.cgns" "$work/run/solution.cgns"; do
  cgnscheck "$f" > "$work/check.log" 2>&1 || { echo "cgnscheck failed on $f:"; cat "$work/check.log"; exit 1; }
  if grep -qE "ERROR|[1-9][0-9]* errors" "$work/check.log"; then
    echo "cgnscheck reports errors in $f:"; grep -E "ERROR|errors" "$work/check.log"; exit 1
  fi
  grep -q "checking complete" "$work/check.log" || { echo "cgnscheck did not finish $f:"; cat "$work/check.log"; exit 1; }
  warnings=$(grep -E '^WARNING' "$work/check.log" || true)
  test "$warnings" = "WARNING:not a CGNS data-name identifier" || {
    echo "cgnscheck warnings in $f other than region's:"; cat "$work/check.log"; exit 1; }
  echo "$(basename "$f"): no errors, only region's warning"
done
