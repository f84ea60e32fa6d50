#!/bin/bash
# `hymesh adapt --resume` on what is not a stopped run: a finished run is not made again (no cycle
# solved, the report unchanged), other settings are refused naming the setting and leave the
# folder as it was, and a folder with no complete cycle starts at cycle 0.
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=(adapt "$SRC/cases/ramp30" --cycles 2 --complexity 300 --iterations 100 --threads 1 --no-pictures)

"$HYMESH" "${args[@]}" -o "$tmp/run" --quiet
cp "$tmp/run/report.json" "$tmp/first.json"

"$HYMESH" "${args[@]}" -o "$tmp/run" --resume >"$tmp/again.out"
grep -q "resuming .* after its complete cycles 0 to 1" "$tmp/again.out"
if grep -q "solving\|^cycle [0-9]*: [0-9]* cells" "$tmp/again.out"; then
  echo "a finished run was solved again:"; cat "$tmp/again.out"; exit 1
fi
/usr/bin/python3 - "$tmp/first.json" "$tmp/run/report.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["finished"] and b["finished"] and a["cycles"] == b["cycles"], "the report changed"
PY

set +e
"$HYMESH" "${args[@]/300/400}" -o "$tmp/run" --resume 2>"$tmp/err" >/dev/null
rc=$?
set -e
test $rc -eq 1 || { echo "other settings: exit $rc"; cat "$tmp/err"; exit 1; }
grep -q "report.json.*cannot resume: the run's setting /complexities/0 was 300.0, it is now 400.0" "$tmp/err" ||
  { cat "$tmp/err"; exit 1; }
cmp "$tmp/first.json" "$tmp/run/report.json"
test -d "$tmp/run/cycle-1"

"$HYMESH" "${args[@]}" -o "$tmp/fresh" --resume >"$tmp/fresh.out"
grep -q "holds no complete cycle; starting at cycle 0" "$tmp/fresh.out"
/usr/bin/python3 -c "
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert [c['cd'] for c in a['cycles']] == [c['cd'] for c in b['cycles']]" "$tmp/first.json" "$tmp/fresh/report.json"
echo ok
