#!/bin/bash
# The kill test of `hymesh adapt --resume`: a loop killed with SIGKILL at random moments (ten
# tries, some killed a second time while resuming) leaves only complete cycle folders, each listed
# in DIR/report.json, and resumed to its end gives the same cells, forces and iterations in every
# cycle as the uninterrupted run. The moments are drawn from HYMESH_KILL_SEED (printed; set it to
# replay a failure).
set -euo pipefail
HYMESH="$1"
SRC="$2"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
seed=${HYMESH_KILL_SEED:-$RANDOM}
echo "kill seed $seed"
args=(adapt "$SRC/cases/ramp30" --cycles 4 --complexity 300,600,900 --threads 1 --no-pictures --quiet)

start=$(date +%s.%N)
"$HYMESH" "${args[@]}" -o "$tmp/ref"
full=$(/usr/bin/python3 -c "import sys; print(round(float(sys.argv[1]) - float(sys.argv[2]), 2))" "$(date +%s.%N)" "$start")
echo "uninterrupted run: $full s"

# Every cycle folder is complete and listed; nothing but complete files outside DIR/incomplete/.
check_complete() {
  /usr/bin/python3 - "$1" <<'PY'
import json, os, sys
d = sys.argv[1]
if not os.path.exists(d):
    sys.exit(0)  # killed before it made its folder
report = os.path.join(d, "report.json")
listed = []
if os.path.exists(report):
    r = json.load(open(report))
    listed = [c["cycle"] for c in r["cycles"]]
    assert r["complete_cycles"] == len(listed), r["complete_cycles"]
    assert listed == list(range(len(listed))), listed
folders = sorted(int(n[6:]) for n in os.listdir(d) if n.startswith("cycle-") and n[6:].isdigit())
# A folder the report does not list yet can only be the one renamed just before the stop.
assert folders[:len(listed)] == listed and len(folders) <= len(listed) + 1, (folders, listed)
for k in folders:
    for f in ("mesh.h5", "solution.h5", "solution.vtu", "metric.h5", "residual.csv", "wall_cp.csv", "report.json"):
        p = os.path.join(d, f"cycle-{k}", f)
        assert os.path.getsize(p) > 0, p
for root, _, files in os.walk(d):
    if os.path.relpath(root, d).startswith("incomplete"):
        continue
    for f in files:
        assert ".tmp" not in f and not f.startswith("."), os.path.join(root, f)
PY
}

# Starts the command in the background and kills it with SIGKILL after $1 seconds (if still running).
run_and_kill() {
  local after="$1"; shift
  "$HYMESH" "$@" &
  local pid=$!
  sleep "$after"
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

times=$(/usr/bin/python3 -c "
import random; r = random.Random($seed); full = $full
print(' '.join(f'{r.uniform(0.05, 0.95 * full):.2f}' for _ in range(10)))")
try=0
for t in $times; do
  try=$((try + 1))
  d="$tmp/try$try"
  run_and_kill "$t" "${args[@]}" -o "$d"
  check_complete "$d"
  complete=$(/usr/bin/python3 -c "import json,os,sys; p=sys.argv[1]; print(json.load(open(p))['complete_cycles'] if os.path.exists(p) else 0)" "$d/report.json")
  if [ $((try % 3)) -eq 0 ]; then
    # A second kill, while resuming.
    run_and_kill 1.5 "${args[@]}" -o "$d" --resume
    check_complete "$d"
  fi
  "$HYMESH" "${args[@]}" -o "$d" --resume
  check_complete "$d"
  echo "try $try: killed after $t s with $complete complete cycles; resumed"
  /usr/bin/python3 - "$tmp/ref/report.json" "$d/report.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert b["finished"] and a["stop_reason"] == b["stop_reason"], (b["finished"], b["stop_reason"])
assert len(a["cycles"]) == len(b["cycles"]) == 4, len(b["cycles"])
for x, y in zip(a["cycles"], b["cycles"]):
    for key in ("cells", "cl", "cd", "cm", "iterations", "converged", "residual_drop_orders"):
        assert x[key] == y[key], (x["cycle"], key, x[key], y[key])
PY
  test ! -e "$d/incomplete"
done
echo ok
