#!/bin/bash
# hymesh convert --su2-config: beside the .su2 mesh an SU2 configuration whose markers are the
# mesh's MARKER_TAGs, with the case's flow; SU2 itself runs it for a few iterations where the
# build in ../shared/tools/su2 is present. A case SU2's export cannot express, or an output that
# is not .su2, is refused with nothing written.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

mkdir "$tmp/out"
"$HYMESH" convert "$SRC/tests/data/mesh_NACA0012_inv.su2" "$tmp/out/naca.su2" \
  --su2-config "$SRC/cases/naca0012/flow_m08.toml" > "$tmp/stdout"
cfg="$tmp/out/naca.cfg"
test -s "$cfg" || fail "no configuration written: $(cat "$tmp/stdout")"
# Every MARKER_TAG of the mesh appears in one marker line of the configuration, and no other.
tags=$(sed -n 's/^MARKER_TAG= *//p' "$tmp/out/naca.su2" | sort | tr '\n' ' ')
listed=$(sed -n -E 's/^MARKER_(EULER|FAR|SYM)= \( (.*) \)$/\2/p' "$cfg" | tr ',' '\n' | tr -d ' ' | sort | tr '\n' ' ')
[ "$tags" = "$listed" ] || fail "mesh markers '$tags', configuration markers '$listed'"
grep -q "^MARKER_EULER= ( airfoil )$" "$cfg" || fail "the wall is not MARKER_EULER: $(cat "$cfg")"
grep -q "^MACH_NUMBER= 0.8$" "$cfg" || fail "Mach number: $(grep MACH "$cfg")"
grep -q "^AOA= 1.25$" "$cfg" || fail "angle: $(grep AOA "$cfg")"
grep -q "^MESH_FILENAME= naca.su2$" "$cfg" || fail "mesh file name: $(grep MESH_FILENAME "$cfg")"

su2="$SRC/../shared/tools/su2/SU2_CFD"
if [ -x "$su2" ]; then
  sed -i 's/^ITER= .*/ITER= 3/' "$cfg"
  (cd "$tmp/out" && timeout 120 "$su2" naca.cfg > su2.log 2>&1) || fail "SU2 did not run it: $(tail -20 "$tmp/out/su2.log")"
  rows=$(($(wc -l < "$tmp/out/history.csv") - 1))
  [ "$rows" -ge 3 ] || fail "SU2's history has $rows rows"
else
  echo "SU2 not found at $su2: its run is skipped"
fi

# The ramp's supersonic inflow has no counterpart here: refused, neither mesh nor configuration.
mkdir "$tmp/ramp"
"$HYMESH" mesh "$SRC/cases/ramp30" -o "$tmp/ramp_mesh" --quiet
rc=0
"$HYMESH" convert "$tmp/ramp_mesh/mesh.h5" "$tmp/ramp/ramp.su2" --su2-config "$SRC/cases/ramp30" \
  > /dev/null 2> "$tmp/err" || rc=$?
[ "$rc" -eq 1 ] || fail "ramp30: exit $rc, expected 1"
grep -q "type 'supersonic_inflow' has no SU2 counterpart" "$tmp/err" || fail "ramp30: $(cat "$tmp/err")"
[ -z "$(ls -A "$tmp/ramp")" ] || fail "ramp30: left $(ls -A "$tmp/ramp")"

rc=0
"$HYMESH" convert "$SRC/tests/data/mesh_NACA0012_inv.su2" "$tmp/out/naca.msh" \
  --su2-config "$SRC/cases/naca0012/flow_m08.toml" > /dev/null 2> "$tmp/err" || rc=$?
[ "$rc" -eq 1 ] || fail ".msh output: exit $rc, expected 1"
grep -q "give an .su2 output" "$tmp/err" || fail ".msh output: $(cat "$tmp/err")"
test ! -e "$tmp/out/naca.msh" || fail ".msh output written"
echo "convert_su2_config: all checks passed"
