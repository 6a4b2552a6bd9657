# Helpers for the batch tests (levitator sweep through GNU Parallel and Slurm).
# Like tests/cli/lib.sh: each check prints "PASS: name" or "FAIL: name"; the
# script ends with "NAME: N passed, N failed" and exits nonzero on a failure.
# Usage, from the top of the source tree:  sh tests/batch/test_X.sh BUILD_DIR
# $LEV (default BUILD_DIR/levitator, made absolute) is the binary; $ROOT the
# source tree; $TMP a scratch folder removed at exit (see at_exit).
set -u
BUILD=${1:-build}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
LEV=${LEV:-$BUILD/levitator}
case $LEV in /*) ;; *) LEV=$(pwd)/$LEV ;; esac
PY=/usr/bin/python3
TMP=$(mktemp -d)
npass=0
nfail=0
at_exit_extra=:
# at_exit CMD: run CMD (before TMP is removed) when the script exits.
at_exit() { at_exit_extra=$1; }
trap 'eval "$at_exit_extra"; rm -rf "$TMP"' EXIT
trap 'exit 130' INT TERM HUP
trap 'exit 141' PIPE   # output cut short (| head): still stop what was started
pass() { echo "PASS: $1"; npass=$((npass + 1)); }
fail() { echo "FAIL: $1"; nfail=$((nfail + 1)); shift; [ $# -gt 0 ] && printf '    %s\n' "$@"; }
# check NAME CMD...: PASS when CMD exits 0 (its output in $TMP/out, $TMP/err).
check() {
    name=$1; shift
    if "$@" >"$TMP/out" 2>"$TMP/err"; then pass "$name"; else
        fail "$name" "exit $?: $*" "$(head -c 600 "$TMP/err")" "$(head -c 300 "$TMP/out")"
    fi
}
# finish NAME: the closing line and the exit status.
finish() {
    echo "$1: $npass passed, $nfail failed"
    [ "$nfail" -eq 0 ] && [ "$npass" -gt 0 ]
    exit $?
}

# require_sweep: the binary exists and knows "sweep" (else one FAIL, and exit).
require_sweep() {
    if [ ! -x "$LEV" ]; then fail "levitator binary at $LEV" "build it first (make)"; finish "$(basename "$0" .sh)"; fi
    if ! "$LEV" --help 2>&1 | grep -q 'levitator sweep'; then
        fail "levitator has a sweep command" "$LEV --help lists no 'levitator sweep'"; finish "$(basename "$0" .sh)"
    fi
}

# write_sweep DIR: a sweep of 6 cases (3 heights x 2 seeds, 0.5 s each) in
# DIR/sweep.yaml, its scene in DIR/scenes/hover.yaml (relative to the sweep file).
write_sweep() {
    mkdir -p "$1/scenes"
    cp "$ROOT/scenes/hover.yaml" "$1/scenes/hover.yaml"
    cat >"$1/sweep.yaml" <<'EOF'
# Six short hover runs: three starting heights, two seeds.
scene: scenes/hover.yaml
set: {duration: 0.5}
grid: {initial.y: [0.1, 0.2, 0.3]}
seeds: [1, 2]
EOF
}

# same_summary A.csv B.csv ROWS: the two summary.csv files hold the same header
# and rows, but for the columns whose name contains "wall_time"; ROWS data rows.
same_summary() {
    "$PY" - "$1" "$2" "$3" <<'EOF'
import csv, sys
a, b, want = sys.argv[1], sys.argv[2], int(sys.argv[3])
def load(p):
    with open(p, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        sys.exit(f"{p}: empty")
    keep = [i for i, name in enumerate(rows[0]) if "wall_time" not in name]
    return [[r[i] if i < len(r) else None for i in keep] for r in rows]
ra, rb = load(a), load(b)
if ra[0] != rb[0]:
    sys.exit(f"headers differ:\n  {ra[0]}\n  {rb[0]}")
if len(ra) - 1 != want or len(rb) - 1 != want:
    sys.exit(f"rows: {len(ra) - 1} and {len(rb) - 1}, want {want}")
for n, (x, y) in enumerate(zip(ra[1:], rb[1:]), 1):
    if x != y:
        diff = [f"{h}: {u} != {v}" for h, u, v in zip(ra[0], x, y) if u != v]
        sys.exit(f"row {n} differs: " + "; ".join(diff))
EOF
}

# cases_in DIR: the case numbers k with a DIR/cases/<k>/summary.json, sorted, one a line.
cases_in() {
    [ -d "$1/cases" ] || return 0
    for d in "$1"/cases/*; do
        [ -f "$d/summary.json" ] && basename "$d"
    done | sort -n
}
