#!/bin/bash
# The output folder is checked before any work: -o naming an existing file, or a folder that
# cannot be made under one (FILE/sub, refused for root too), stops mesh, solve and adapt at
# once (well under the seconds that meshing naca0012 takes) with exit 1 and a message naming
# the path, and leaves nothing behind.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
echo "not a folder" > "$tmp/file"
check() {  # check EXPECTED_TEXT HYMESH_ARGS...
  local expected="$1"
  shift
  local t0 t1 rc=0
  t0=$(date +%s%N)
  "$HYMESH" "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
  t1=$(date +%s%N)
  test $rc -eq 1 || fail "hymesh $*: expected exit 1, got $rc: $(cat "$tmp/err")"
  grep -qF -- "$expected" "$tmp/err" || fail "hymesh $*: message without '$expected': $(cat "$tmp/err")"
  local ms=$(((t1 - t0) / 1000000))
  test $ms -lt 1500 || fail "hymesh $*: took $ms ms, the check is not first"
  test "$(cat "$tmp/file")" = "not a folder" || fail "hymesh $*: the file was changed"
}
for cmd in mesh solve adapt; do
  check "output folder '$tmp/file': it exists and is not a folder" $cmd "$SRC/cases/naca0012" -o "$tmp/file"
  check "output folder '$tmp/file/sub': it cannot be made: '$tmp/file' is not a folder" \
    $cmd "$SRC/cases/naca0012" -o "$tmp/file/sub"
done
# A folder to be made in a writable place passes the check (the run then fails on its bad case).
rc=0
"$HYMESH" mesh "$tmp/missing_case" -o "$tmp/new/deeper" > /dev/null 2> "$tmp/err" || rc=$?
test $rc -eq 1 || fail "mesh of a missing case: exit $rc"
if grep -q "output folder" "$tmp/err"; then fail "a makeable folder was refused: $(cat "$tmp/err")"; fi
echo ok
