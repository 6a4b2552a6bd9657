# levitator sweep: case order, every case equal to a plain run of it (bit for
# bit), the same table whatever --jobs, resume after SIGINT/SIGTERM, bad sweep
# files (exit 2, FILE:LINE: KEY), outputs per case.  (GNU Parallel, --shard and
# Slurm: tests/batch/.)
. tests/cli/lib.sh
PY=/usr/bin/python3
mkdir -p "$TMP/s/scenes"
cp scenes/wall_contact.yaml "$TMP/s/scenes/wall.yaml"
cat >"$TMP/s/sweep.yaml" <<'YAML'
# 2 x 2 grid x 2 Monte Carlo samples x 2 seeds = 16 cases of 0.3 s
scene: scenes/wall.yaml
set: {duration: 0.3, output.csv_period: 0}
grid:
  disturbance.force_std: [0.004, 0.008]
  motor.v_max: [6.0, 9.0]
samples: {count: 2, seed: 5, keys: {sphere.mass: {uniform: [0.0018, 0.0022]}}}
seeds: [3, 4]
outputs: [csv, events]
report: {metrics: [y.max, contact.wall.time]}
YAML
expect_exit sweep_runs 0 timeout 120 "$LEV" sweep "$TMP/s/sweep.yaml" --out "$TMP/o1" --jobs 2
[ "$(ls "$TMP/o1/cases" | wc -l)" -eq 16 ] && pass sweep_16_cases || fail sweep_16_cases "$(ls "$TMP/o1/cases")"

# ---- case order and the contract's files -----------------------------------------
if $PY - "$TMP/o1" <<'PYEOF'
import csv, json, sys, itertools
d = sys.argv[1]
meta = json.load(open(f"{d}/sweep.json"))
assert meta["cases"] == 16 and meta["grid"] == ["disturbance.force_std", "motor.v_max"], meta
assert meta["seeds"] is True and meta["samples"] == ["sphere.mass"], meta
assert meta["report"] == {"metrics": ["y.max", "contact.wall.time"]}, meta
# grid in file order, its last key fastest; then the samples; the seeds innermost
want = [(f, v, s, seed) for f, v in itertools.product(["0.004", "0.008"], ["6.0", "9.0"])
        for s in range(2) for seed in (3, 4)]
masses = {}
for k, (f, v, s, seed) in enumerate(want):
    c = json.load(open(f"{d}/cases/{k}/summary.json"))
    p = c["params"]
    assert c["case"] == k and c["seed"] == seed, (k, c["case"], c["seed"])
    assert p["disturbance.force_std"] == float(f) and p["motor.v_max"] == float(v), (k, p)
    m = p["sphere.mass"]
    assert 0.0018 <= m < 0.0022, m
    masses.setdefault(s, set()).add(m)
    assert c["outputs"] == {"csv": "run.csv", "events": "events.csv"}, c["outputs"]
# one mass per sample, the same for every grid point and seed; two samples differ
assert all(len(v) == 1 for v in masses.values()) and masses[0] != masses[1], masses
rows = list(csv.reader(open(f"{d}/summary.csv")))
h = rows[0]
assert h[:5] == ["case", "disturbance.force_std", "motor.v_max", "sphere.mass", "seed"] and h[5] == "ok", h
for col in ("y.max", "contact.wall.time", "saturated.voltage.count"):
    assert col in h, col
assert [r[0] for r in rows[1:]] == [str(k) for k in range(16)]
assert [r[1:3] for r in rows[1:]] == [[f, v] for f, v, s, seed in want]
PYEOF
then pass sweep_order_files; else fail sweep_order_files; fi

# ---- every case = levitator run SCENE --set ... of it, bit for bit ------------------
bad=""
for k in 0 5 10 15; do
    set -- $($PY -c "
import json; p = json.load(open('$TMP/o1/cases/$k/summary.json'))
print(' '.join(f'--set {k}={v!r}' for k, v in p['params'].items()), f'--set seed={p[\"seed\"]}')" | tr -d "'")
    "$LEV" run "$TMP/s/scenes/wall.yaml" --set duration=0.3 --set output.csv_period=0 "$@" \
        --csv "$TMP/r.csv" --events "$TMP/r_ev.csv" --summary "$TMP/r.json" --quiet 2>/dev/null
    cmp -s "$TMP/r.csv" "$TMP/o1/cases/$k/run.csv" || bad="$bad csv$k"
    cmp -s "$TMP/r_ev.csv" "$TMP/o1/cases/$k/events.csv" || bad="$bad events$k"
    $PY - "$TMP/r.json" "$TMP/o1/cases/$k/summary.json" <<'PYEOF' || bad="$bad summary$k"
import json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for s in (a, b):
    for key in ("wall_time", "scene", "case", "params", "seed", "outputs"):
        s.pop(key, None)
assert a == b, [k for k in a if a[k] != b.get(k)]
PYEOF
done
[ -z "$bad" ] && pass sweep_case_equals_run || fail sweep_case_equals_run "$bad"

# ---- the same table whatever --jobs (but wall_time) --------------------------------
expect_exit sweep_jobs1 0 timeout 120 "$LEV" sweep "$TMP/s/sweep.yaml" --out "$TMP/o2" --jobs 1
same() {
    $PY - "$1" "$2" <<'PYEOF'
import csv, sys
def load(p):
    rows = list(csv.reader(open(p)))
    keep = [i for i, n in enumerate(rows[0]) if "wall_time" not in n]
    return [[r[i] for i in keep] for r in rows]
a, b = load(sys.argv[1]), load(sys.argv[2])
assert a == b and len(a) > 1
PYEOF
}
same "$TMP/o1/summary.csv" "$TMP/o2/summary.csv" && pass sweep_jobs_1_equals_2 || fail sweep_jobs_1_equals_2
# the only differing columns are the wall times
[ "$(cut -d, -f1-7 "$TMP/o1/summary.csv")" = "$(cut -d, -f1-7 "$TMP/o2/summary.csv")" ] && pass sweep_leading_columns_equal ||
    fail sweep_leading_columns_equal

# ---- resume: a rerun runs nothing, touches nothing ---------------------------------
ls -l --time-style=full-iso "$TMP/o1/cases/3/" >"$TMP/before"
expect_exit sweep_rerun 0 "$LEV" sweep "$TMP/s/sweep.yaml" --out "$TMP/o1" --jobs 2
expect_grep sweep_rerun_skips '0 cases run .* 16 finished before' "$TMP/err"
ls -l --time-style=full-iso "$TMP/o1/cases/3/" >"$TMP/after"
cmp -s "$TMP/before" "$TMP/after" && pass sweep_rerun_untouched || fail sweep_rerun_untouched

# ---- SIGINT / SIGTERM: exit 128 + signal, only finished cases, resume to the same table
cat >"$TMP/s/long.yaml" <<'YAML'
scene: scenes/wall.yaml
set: {duration: 20}
grid: {disturbance.force_std: [0.002, 0.004, 0.006, 0.008, 0.010, 0.012]}
seeds: {from: 1, count: 2}
YAML
for sig in INT TERM; do
    out=$TMP/long_$sig
    "$LEV" sweep "$TMP/s/long.yaml" --out "$out" --jobs 2 --quiet 2>"$TMP/err_$sig" &
    pid=$!
    # wait for the first finished case, then interrupt the parent alone
    i=0; while [ "$i" -lt 200 ] && ! ls "$out"/cases/*/summary.json >/dev/null 2>&1; do sleep 0.05; i=$((i + 1)); done
    kill -"$sig" "$pid"
    wait "$pid"; rc=$?
    case $sig in INT) want=130 ;; *) want=143 ;; esac
    [ "$rc" -eq "$want" ] && pass "sweep_sig$sig exit $want" || fail "sweep_sig$sig exit $want" "exit $rc" "$(cat "$TMP/err_$sig")"
    n_done=$(ls "$out"/cases/*/summary.json 2>/dev/null | wc -l)
    n_dirs=$(ls "$out/cases" | wc -l)
    strays=$(find "$out" -name '*.tmp*' -o -name '.*' -type f | wc -l)
    if [ "$n_done" -ge 1 ] && [ "$n_done" -lt 12 ] && [ "$n_dirs" -eq "$n_done" ] && [ "$strays" -eq 0 ]; then
        pass "sweep_sig$sig only finished cases ($n_done)"
    else
        fail "sweep_sig$sig only finished cases" "summaries $n_done, folders $n_dirs, temporaries $strays" "$(find "$out" | head -n 40)"
    fi
    ls -l --time-style=full-iso "$out"/cases/* >"$TMP/kept"
    expect_exit "sweep_sig$sig resume" 0 timeout 300 "$LEV" sweep "$TMP/s/long.yaml" --out "$out" --jobs 2
    ls -l --time-style=full-iso "$out"/cases/* >"$TMP/kept2"
    # the finished ones were not run again: their listing lines are all still there
    missing=$(grep -v -x -F -f "$TMP/kept2" "$TMP/kept" | grep -c summary.json)
    [ "$missing" -eq 0 ] && pass "sweep_sig$sig finished cases untouched" || fail "sweep_sig$sig finished cases untouched"
    [ "$(ls "$out"/cases/*/summary.json | wc -l)" -eq 12 ] && pass "sweep_sig$sig resume completes" || fail "sweep_sig$sig resume completes"
done
expect_exit sweep_long_fresh 0 timeout 300 "$LEV" sweep "$TMP/s/long.yaml" --out "$TMP/long_fresh" --jobs 2
same "$TMP/long_INT/summary.csv" "$TMP/long_fresh/summary.csv" && pass sweep_resumed_equals_fresh || fail sweep_resumed_equals_fresh

# ---- outputs: snapshot (and video) per case -----------------------------------------
cat >"$TMP/s/pics.yaml" <<'YAML'
scene: scenes/wall.yaml
set: {duration: 0.2, render.width: 160, render.height: 120, render.fps: 10}
grid: {disturbance.force_std: [0.0, 0.01]}
outputs: [snapshot, video]
snapshot: 0.1
YAML
expect_exit sweep_pictures 0 timeout 120 "$LEV" sweep "$TMP/s/pics.yaml" --out "$TMP/pics" --jobs 2
[ -s "$TMP/pics/cases/1/snapshot.png" ] && [ -s "$TMP/pics/cases/1/video.mp4" ] && pass sweep_pictures_written || fail sweep_pictures_written "$(ls "$TMP/pics/cases/1")"

# ---- bad sweep files: exit 2, FILE:LINE: KEY, nothing created ---------------------------
bad_sweep() {   # NAME LINE KEY-PATTERN YAML
    printf '%s\n' "$4" >"$TMP/s/bad.yaml"
    rm -rf "$TMP/bad_out"
    "$LEV" sweep "$TMP/s/bad.yaml" --out "$TMP/bad_out" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ "$rc" -eq 2 ] && grep -q -- "bad.yaml:$2: $3" "$TMP/err" && [ ! -e "$TMP/bad_out" ]; then pass "sweep_bad: $1"
    else fail "sweep_bad: $1" "exit $rc, want 2 and bad.yaml:$2: $3" "$(cat "$TMP/err")"; fi
}
bad_sweep unknown_key 2 'bogus: unknown key' 'scene: scenes/wall.yaml
bogus: 1'
bad_sweep no_scene 1 'scene: missing' 'grid: {duration: [1]}'
bad_sweep grid_value_out_of_range 3 'grid.motor.v_max: --set motor.v_max' 'scene: scenes/wall.yaml
grid:
  motor.v_max: [6.0, -1]'
bad_sweep grid_unknown_key 2 'grid.motor.vmax: --set motor.vmax: unknown key' 'scene: scenes/wall.yaml
grid: {motor.vmax: [1]}'
bad_sweep grid_not_list 2 'grid.dt: must be a non-empty list' 'scene: scenes/wall.yaml
grid: {dt: 0.001}'
bad_sweep seeds_negative 2 'seeds: must be an integer' 'scene: scenes/wall.yaml
seeds: [1, -2]'
bad_sweep samples_dist 3 'samples.keys.sphere.mass: unknown distribution' 'scene: scenes/wall.yaml
samples:
  {count: 2, seed: 1, keys: {sphere.mass: {triangle: [1, 2]}}}'
bad_sweep samples_range 2 'samples.keys.sphere.mass: uniform' 'scene: scenes/wall.yaml
samples: {count: 2, seed: 1, keys: {sphere.mass: {uniform: [2, 1]}}}'
bad_sweep outputs_unknown 2 "outputs: unknown output 'pdf'" 'scene: scenes/wall.yaml
outputs: [csv, pdf]'
bad_sweep snapshot_no_time 2 'outputs: snapshot needs its time' 'scene: scenes/wall.yaml
outputs: [snapshot]'
bad_sweep scene_missing 1 'scene: .*cannot read' 'scene: scenes/nothere.yaml'
bad_sweep set_bad 2 'set.duration: --set duration' 'scene: scenes/wall.yaml
set: {duration: -1}'
bad_sweep yaml_syntax '[23]' 'sweep: YAML' 'scene: scenes/wall.yaml
grid: [unclosed'
bad_sweep duplicate 2 'sweep: duplicate key' 'scene: scenes/wall.yaml
scene: scenes/wall.yaml'
bad_sweep second_document 4 'sweep: more than one YAML document' 'scene: scenes/wall.yaml
grid: {duration: [1]}
---
grid: {duration: [2, 3]}'
bad_sweep duplicate_anchor 3 'sweep: YAML: found duplicate anchor' 'scene: scenes/wall.yaml
set: {duration: &d 1}
grid: {dt: [&d 0.001]}'
expect_exit sweep_case_out_of_range 2 "$LEV" sweep "$TMP/s/sweep.yaml" --out "$TMP/x" --case 16
expect_exit sweep_bad_shard 2 "$LEV" sweep "$TMP/s/sweep.yaml" --out "$TMP/x" --shard 3/3
expect_exit sweep_no_out 2 "$LEV" sweep "$TMP/s/sweep.yaml"
expect_exit sweep_list_and_collect 2 "$LEV" sweep "$TMP/s/sweep.yaml" --out "$TMP/x" --list --collect
[ ! -e "$TMP/x" ] && pass sweep_usage_creates_nothing || fail sweep_usage_creates_nothing
