# levitator sweep without Slurm: the --list commands through GNU Parallel,
# then --collect, give the summary.csv of a local sweep (--jobs 2); --shard I/3
# for I = 0, 1, 2 runs every case exactly once; --collect names missing cases.
# Usage: sh tests/batch/test_parallel.sh BUILD_DIR
. "$(dirname "$0")/lib.sh"
require_sweep
command -v parallel >/dev/null 2>&1 || { echo "parallel: skipped: GNU Parallel not installed (make deps)"; exit 0; }
PATH="$(dirname "$LEV"):$PATH"; export PATH   # the listed commands may name "levitator"
write_sweep "$TMP"
sw=$TMP/sweep.yaml
N=6

# --- the reference: one local sweep on 2 cores ---------------------------------
check "local sweep --jobs 2" "$LEV" sweep "$sw" --out "$TMP/local" --jobs 2
[ -f "$TMP/local/summary.csv" ] && pass "local sweep writes summary.csv" || fail "local sweep writes summary.csv"

# --- --list | parallel, then --collect ----------------------------------------
"$LEV" sweep "$sw" --list --out "$TMP/par" >"$TMP/list" 2>"$TMP/err"; rc=$?
[ "$rc" -eq 0 ] && pass "--list exits 0" || fail "--list exits 0" "exit $rc" "$(head -c 600 "$TMP/err")"
[ "$(wc -l <"$TMP/list")" -eq "$N" ] && pass "--list prints one command per case ($N)" ||
    fail "--list prints one command per case" "$(head -n 10 "$TMP/list")"
k=0; bad=""
while IFS= read -r line; do
    case $line in *sweep*"--case $k"[!0-9]*--out*) ;; *) bad="$bad [$line]" ;; esac
    k=$((k + 1))
done <"$TMP/list"
[ -z "$bad" ] && pass "--list: levitator sweep FILE --case K --out DIR, K = 0..$((N - 1))" || fail "--list lines" "$bad"
[ -z "$(cases_in "$TMP/par")" ] && pass "--list runs no case" || fail "--list runs no case" "$(cases_in "$TMP/par" | tr '\n' ' ')"
if parallel --will-cite -j2 --halt now,fail=1 <"$TMP/list" >"$TMP/out" 2>"$TMP/err"; then
    pass "parallel -j2 runs the listed commands"
else
    fail "parallel -j2 runs the listed commands" "$(head -c 600 "$TMP/err")"
fi
[ "$(cases_in "$TMP/par" | tr '\n' ' ')" = "0 1 2 3 4 5 " ] && pass "every case has its summary.json" ||
    fail "every case has its summary.json" "got: $(cases_in "$TMP/par" | tr '\n' ' ')"
check "--collect after parallel exits 0" "$LEV" sweep "$sw" --collect --out "$TMP/par"
if same_summary "$TMP/par/summary.csv" "$TMP/local/summary.csv" "$N" 2>"$TMP/err"; then
    pass "parallel + collect gives the local summary.csv (but wall_time)"
else
    fail "parallel + collect gives the local summary.csv" "$(cat "$TMP/err")"
fi

# --- --shard I/3: each case once, case k in shard k mod 3 ------------------------
all=""
for i in 0 1 2; do
    check "--shard $i/3 exits 0" "$LEV" sweep "$sw" --shard "$i/3" --out "$TMP/shard$i"
    got=$(cases_in "$TMP/shard$i" | tr '\n' ' ')
    want=""; k=$i
    while [ "$k" -lt "$N" ]; do want="$want$k "; k=$((k + 3)); done
    [ "$got" = "$want" ] && pass "--shard $i/3 runs cases $want" || fail "--shard $i/3 runs cases $want" "got: $got"
    all="$all$got"
done
union=$(echo "$all" | tr ' ' '\n' | grep . | sort -n | tr '\n' ' ')
dups=$(echo "$all" | tr ' ' '\n' | grep . | sort -n | uniq -d | tr '\n' ' ')
[ "$union" = "0 1 2 3 4 5 " ] && pass "the shards cover cases 0..$((N - 1))" || fail "the shards cover cases 0..$((N - 1))" "union: $union"
[ -z "$dups" ] && pass "no case in two shards" || fail "no case in two shards" "twice: $dups"
# The three shards into one folder: collect as with parallel.
for i in 0 1 2; do "$LEV" sweep "$sw" --shard "$i/3" --out "$TMP/shards" >/dev/null 2>&1; done
check "--collect after the shards exits 0" "$LEV" sweep "$sw" --collect --out "$TMP/shards"
if same_summary "$TMP/shards/summary.csv" "$TMP/local/summary.csv" "$N" 2>"$TMP/err"; then
    pass "shards + collect gives the local summary.csv (but wall_time)"
else
    fail "shards + collect gives the local summary.csv" "$(cat "$TMP/err")"
fi

# --- --collect with a case missing: nonzero, and the case named -----------------
"$LEV" sweep "$sw" --collect --out "$TMP/shard1" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" -ne 0 ] && pass "--collect with missing cases exits nonzero" || fail "--collect with missing cases exits nonzero"
grep -qw 0 "$TMP/out" "$TMP/err" && grep -qw 5 "$TMP/out" "$TMP/err" &&
    pass "--collect names the missing cases" || fail "--collect names the missing cases" "$(head -c 600 "$TMP/err")"

finish test_parallel
