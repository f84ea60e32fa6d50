#!/usr/bin/env bash
# hymesh convert on bad input: non-zero exit, a message naming file and line, and no output file
# (nor a temporary) left behind; on good input: exit 0, the output exists and reads back.
# Usage: convert_errors.sh HYMESH_BINARY SOURCE_DIR
set -u
hymesh=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

good_su2='NDIME= 2
NELEM= 2
5 0 1 2
5 0 2 3
NPOIN= 4
0 0
1 0
1 1
0 1
NMARK= 1
MARKER_TAG= wall
MARKER_ELEMS= 4
3 0 1
3 1 2
3 2 3
3 3 0'

# name | file text | line the message must name | piece of the message. The input is read before
# anything is written, so the output format matters little: every format for the first case,
# two for the rest (each run costs a program start).
outputs="out.vtu out.su2 out.msh out.h5"
check_bad() {
  local name=$1 text=$2 line=$3 what=$4
  printf '%s' "$text" > "$tmp/$name"
  for out in $outputs; do
    rm -rf "$tmp/outdir" && mkdir "$tmp/outdir"
    "$hymesh" convert "$tmp/$name" "$tmp/outdir/$out" > "$tmp/stdout" 2> "$tmp/stderr"
    local rc=$?
    [ "$rc" -eq 1 ] || fail "$name -> $out: exit code $rc, expected 1"
    grep -qF "$name:$line:" "$tmp/stderr" || fail "$name -> $out: message does not name $name:$line: $(cat "$tmp/stderr")"
    grep -qF "$what" "$tmp/stderr" || fail "$name -> $out: message lacks '$what': $(cat "$tmp/stderr")"
    [ -z "$(ls -A "$tmp/outdir")" ] || fail "$name -> $out: left $(ls -A "$tmp/outdir")"
  done
}

check_bad empty.su2 "" 1 "empty file"
outputs="out.vtu out.msh"
check_bad truncated.su2 "$(printf '%s' "$good_su2" | head -n 7)" 8 "end of file"
check_bad nan.su2 "$(printf '%s' "$good_su2" | sed '7s/.*/1 nan/')" 7 "not a finite"
check_bad code.su2 "$(printf '%s' "$good_su2" | sed '4s/^5/8/')" 4 "unknown element type code 8"
check_bad range.su2 "$(printf '%s' "$good_su2" | sed '4s/3$/4/')" 4 "references point 4"
check_bad count.su2 "$(printf '%s' "$good_su2" | sed '2s/2/3/')" 5 "announced 3"
check_bad marker.su2 "$(printf '%s' "$good_su2" | sed '16s/.*/3 3 9/')" 16 "beyond NPOIN"
check_bad old.msh "$(printf '$MeshFormat\n2.2 0 8\n$EndMeshFormat\n')" 2 "only ASCII MSH 4.1 is supported"

# A mesh that reads but is invalid (its second triangle a copy of the first): refused with exit 3
# and the problems listed, nothing written; written with --allow-invalid, the problems on stderr.
dup_su2='NDIME= 2
NELEM= 2
5 0 1 2
5 0 1 2
NPOIN= 3
0 0
1 0
1 1
NMARK= 1
MARKER_TAG= wall
MARKER_ELEMS= 3
3 0 1
3 1 2
3 2 0'
printf '%s\n' "$dup_su2" > "$tmp/dup.su2"
rm -rf "$tmp/outdir" && mkdir "$tmp/outdir"
"$hymesh" convert "$tmp/dup.su2" "$tmp/outdir/dup.su2" > "$tmp/stdout" 2> "$tmp/stderr"
rc=$?
[ "$rc" -eq 3 ] || fail "invalid mesh: exit code $rc, expected 3"
grep -qF "dup.su2: the mesh is invalid" "$tmp/stderr" || fail "invalid mesh: no message naming the file: $(cat "$tmp/stderr")"
grep -qF "runs the same direction in cells 0 and 1" "$tmp/stderr" || fail "invalid mesh: problems not listed: $(cat "$tmp/stderr")"
[ -z "$(ls -A "$tmp/outdir")" ] || fail "invalid mesh: left $(ls -A "$tmp/outdir")"
"$hymesh" convert "$tmp/dup.su2" "$tmp/outdir/dup.vtu" --allow-invalid > "$tmp/stdout" 2> "$tmp/stderr" ||
  fail "invalid mesh with --allow-invalid: exit $?: $(cat "$tmp/stderr")"
[ -s "$tmp/outdir/dup.vtu" ] || fail "invalid mesh with --allow-invalid: nothing written"
grep -qF "written as asked" "$tmp/stderr" || fail "invalid mesh with --allow-invalid: no warning: $(cat "$tmp/stderr")"

# The good square converts to every format and back.
printf '%s\n' "$good_su2" > "$tmp/good.su2"
for out in good.msh good.vtu good.h5 again.su2; do
  if ! "$hymesh" convert "$tmp/good.su2" "$tmp/$out" > "$tmp/stdout" 2> "$tmp/stderr"; then
    fail "good.su2 -> $out failed: $(cat "$tmp/stderr")"
  fi
  [ -s "$tmp/$out" ] || fail "good.su2 -> $out: no output"
  grep -q "4 points, 2 cells" "$tmp/stdout" || fail "good.su2 -> $out: summary: $(cat "$tmp/stdout")"
done
[ -s "$tmp/good.xdmf" ] || fail "good.h5 written without its .xdmf sidecar"
for back in good.msh good.h5 good.xdmf again.su2; do
  "$hymesh" convert "$tmp/$back" "$tmp/back_$back.su2" > "$tmp/stdout" 2> "$tmp/stderr" || fail "$back does not read back: $(cat "$tmp/stderr")"
  grep -q "4 points, 2 cells .*wall 4" "$tmp/stdout" || fail "$back read back as: $(cat "$tmp/stdout")"
done

# The shipped NACA0012 mesh converts (10,216 triangles) to a .vtu with quality fields.
naca="$src/tests/data/mesh_NACA0012_inv.su2"
if "$hymesh" convert "$naca" "$tmp/naca.vtu" > "$tmp/stdout" 2> "$tmp/stderr"; then
  grep -q "5233 points, 10216 cells" "$tmp/stdout" || fail "naca summary: $(cat "$tmp/stdout")"
  grep -q 'Name="quality_min_angle"' "$tmp/naca.vtu" || fail "naca.vtu has no quality fields"
else
  fail "naca -> vtu failed: $(cat "$tmp/stderr")"
fi

# An unknown output extension is refused before anything is read or written.
"$hymesh" convert "$naca" "$tmp/naca.stl" > /dev/null 2> "$tmp/stderr" && fail "convert to .stl succeeded"
[ -e "$tmp/naca.stl" ] && fail "naca.stl written"

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "convert_errors: all checks passed"
