# levitator sweep on a real (single-node, local) Slurm: tools/slurm/sweep.sbatch
# as an array of 3 tasks over 6 cases (sbatch --wait), the --collect job after
# it (--dependency=afterok), and the summary.csv compared with a local sweep.
# The cluster comes from tools/slurm/local-cluster.sh (root, the Debian slurm
# and munge packages); when it cannot start, the test prints
# "slurm: skipped: REASON" and exits 0.
# Usage: sh tests/batch/test_slurm.sh BUILD_DIR
# Environment: LEV_SLURM_PORT (default 6917, apart from a cluster of one's own
# on 6817), LEV_SLURM_TIMEOUT (seconds for each sbatch --wait, default 300).
. "$(dirname "$0")/lib.sh"
require_sweep
state=$TMP/slurm
export LEV_SLURM_PORT=${LEV_SLURM_PORT:-6917}
export SLURM_CONF=$state/slurm.conf
limit=${LEV_SLURM_TIMEOUT:-300}
cluster="$ROOT/tools/slurm/local-cluster.sh"
sbatch_script="$ROOT/tools/slurm/sweep.sbatch"

skip() { echo "slurm: skipped: $*"; exit 0; }
command -v sbatch >/dev/null 2>&1 || skip "sbatch not installed (make deps)"
at_exit 'sh "$cluster" stop "$state" >/dev/null 2>&1'
if ! sh "$cluster" start "$state" >"$TMP/start.out" 2>"$TMP/start.err"; then
    why=$(cat "$TMP/start.err" "$TMP/start.out" | grep . | head -n 1)
    skip "${why:-tools/slurm/local-cluster.sh start failed}"
fi
echo "# $(grep "up in" "$TMP/start.out")"
pass "local cluster starts, node idle"

write_sweep "$TMP"
sw=$TMP/sweep.yaml
N=6
out=$TMP/slurm-out
export LEVITATOR="$LEV"

# --- the array: 3 tasks, 2 cases each -------------------------------------------
t0=$(date +%s)
jid=$(timeout "$limit" sbatch --parsable --wait --array=0-2 --chdir="$TMP" --output="$TMP/task-%a.out" \
    "$sbatch_script" "$sw" "$out" 2>"$TMP/err"); rc=$?
echo "# sbatch --wait of the 3-task array: $(($(date +%s) - t0)) s"
[ "$rc" -eq 0 ] && pass "sbatch --wait --array=0-2 sweep.sbatch exits 0" ||
    fail "sbatch --wait --array=0-2 sweep.sbatch exits 0" "exit $rc" "$(head -c 600 "$TMP/err")" \
        "$(cat "$TMP"/task-*.out 2>/dev/null | head -c 1200)"
[ "$rc" -eq 124 ] && scancel "${jid%%;*}" 2>/dev/null
jid=${jid%%;*}
bad=""
for i in 0 1 2; do grep -q "shard $i/3 " "$TMP/task-$i.out" 2>/dev/null || bad="$bad $i"; done
[ -z "$bad" ] && pass "array task I runs --shard I/3" || fail "array task I runs --shard I/3" "not in the logs of task:$bad" \
    "$(head -c 600 "$TMP/task-0.out" 2>/dev/null)"
[ "$(cases_in "$out" | tr '\n' ' ')" = "0 1 2 3 4 5 " ] && pass "every case has its summary.json" ||
    fail "every case has its summary.json" "got: $(cases_in "$out" | tr '\n' ' ')"

# --- collect: a dependent job, as the sbatch script's comments say ---------------
cid=$(timeout "$limit" sbatch --parsable --wait --dependency=afterok:"$jid" --chdir="$TMP" \
    --output="$TMP/collect.out" "$sbatch_script" --collect "$sw" "$out" 2>"$TMP/err"); rc=$?
[ "$rc" -eq 0 ] && pass "sbatch --dependency=afterok sweep.sbatch --collect exits 0" ||
    fail "sbatch --dependency=afterok sweep.sbatch --collect exits 0" "exit $rc" "$(head -c 600 "$TMP/err")" \
        "$(head -c 600 "$TMP/collect.out" 2>/dev/null)"
[ "$rc" -eq 124 ] && scancel "${cid%%;*}" 2>/dev/null
[ -f "$out/summary.csv" ] && pass "the collect job writes summary.csv" || fail "the collect job writes summary.csv"
cp "$out/summary.csv" "$TMP/job-summary.csv" 2>/dev/null
check "--collect again, outside Slurm" "$LEV" sweep "$sw" --collect --out "$out"
cmp -s "$out/summary.csv" "$TMP/job-summary.csv" && pass "collect twice gives the same summary.csv" ||
    fail "collect twice gives the same summary.csv"

# --- the same sweep on this machine alone ------------------------------------------
check "local sweep --jobs 2" "$LEV" sweep "$sw" --out "$TMP/local" --jobs 2
if same_summary "$out/summary.csv" "$TMP/local/summary.csv" "$N" 2>"$TMP/err"; then
    pass "Slurm array + collect gives the local summary.csv (but wall_time), $N rows"
else
    fail "Slurm array + collect gives the local summary.csv" "$(cat "$TMP/err")"
fi

finish test_slurm
