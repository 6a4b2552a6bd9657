# The third rig (preset floatshield: fan.model airspeed, motor.model lag) from
# the command line, the sensor applied in open loop (the y_measured column,
# checked against the sensor model computed here), and the PT2 motor started
# with a fan acceleration (initial.omega_rate, against its analytic response).
. tests/cli/lib.sh
T="timeout 60"
PY=python3

for s in floatshield_hover floatshield_pulse; do
    expect_exit "run $s exits 0" 0 $T "$LEV" run scenes/$s.yaml --quiet --csv "$TMP/$s.csv"
done
head -n 1 "$TMP/floatshield_pulse.csv" | grep -q ',cap,y_measured$' &&
    pass "floatshield: open loop with the preset's sensor writes y_measured" ||
    fail "floatshield: y_measured column" "$(head -n 1 "$TMP/floatshield_pulse.csv")"
expect_exit "keys lists the airspeed law" 0 "$LEV" keys
expect_grep "keys: fan.height_decay" 'fan.height_decay *1/s' "$TMP/out"
expect_grep "keys: motor.model lag" 'dc, pt2 or lag' "$TMP/out"
expect_grep "keys: initial.airspeed" 'initial.airspeed *m/s' "$TMP/out"

# --- the sensor in open loop: quantisation, delay and period, no noise ---------------
$T "$LEV" run scenes/floatshield_pulse.yaml --quiet --csv "$TMP/q.csv" --set sensor.noise_std=0 \
    --set sensor.quantization=0.002 --set sensor.delay=0.02 --set sensor.period=0.005 2>"$TMP/err"
if $PY - "$TMP/q.csv" <<'PYEOF' 2>"$TMP/pyerr"
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1])))
t = [float(r["t"]) for r in rows]; y = [float(r["y"]) for r in rows]; ym = [float(r["y_measured"]) for r in rows]
dt, Ts, D, q, top = 0.001, 0.005, 0.02, 0.002, 0.254
read = lambda v: min(max(q * round(v / q), 0.0), top)
bad = checked = 0
for k, tk in enumerate(t):
    j = int(math.floor(tk / Ts + 1e-9))              # the last sample instant
    r = max(0, int(math.floor((j * Ts - D) / Ts + 1e-9)))   # the newest reading past the delay
    yr = y[int(round(r * Ts / dt))]
    if abs(yr / q - math.floor(yr / q) - 0.5) < 1e-4: continue   # a tie at the CSV's nm
    checked += 1
    if abs(ym[k] - read(yr)) > 1e-9: bad += 1
assert checked > 5000 and bad == 0, (checked, bad)
assert max(y) > 0.05 and len(set(ym)) > 20
PYEOF
then pass "y_measured = the quantised, delayed, sampled height"; else fail "y_measured model" "$(cat "$TMP/pyerr")"; fi

# --- noise: the readings' scatter about the truth (no quantisation) ------------------
$T "$LEV" run scenes/floatshield_hover.yaml --quiet --csv "$TMP/n.csv" --set sensor.quantization=0 \
    --set sensor.noise_std=0.002 --set sensor.period=0 --set duration=20 --set dt=0.002 2>"$TMP/err"
if $PY - "$TMP/n.csv" <<'PYEOF' 2>"$TMP/pyerr"
import csv, sys, statistics
rows = list(csv.DictReader(open(sys.argv[1])))
e = [float(r["y_measured"]) - float(r["y"]) for r in rows]
s = statistics.pstdev(e); mu = statistics.fmean(e)
assert abs(s - 0.002) < 0.0001 and abs(mu) < 0.0001, (s, mu)
PYEOF
then pass "y_measured noise: std 2 mm"; else fail "y_measured noise" "$(cat "$TMP/pyerr")"; fi

# --- no sensor keys, no column; closed loop keeps its own -----------------------------
$T "$LEV" run scenes/paper_pulse.yaml --quiet --csv "$TMP/p.csv" --set duration=0.1 2>"$TMP/err"
head -n 1 "$TMP/p.csv" | grep -q y_measured && fail "no sensor: no y_measured" || pass "no sensor: no y_measured"
$T "$LEV" run scenes/pid_setpoints.yaml --quiet --csv "$TMP/c.csv" --set duration=0.1 2>"$TMP/err"
head -n 1 "$TMP/c.csv" | grep -q y_measured && fail "closed loop: y_meas only" || pass "closed loop: y_meas only"

# --- PT2 motor started accelerating: w(t) = r e^{-d t/T} sin(wd t) / wd -----------------
$T "$LEV" run scenes/balltube_tud_pulse.yaml --quiet --csv "$TMP/r.csv" --set initial.omega_rate=1000 \
    --set input.base=0 --set input.level=0 --set duration=0.5 2>"$TMP/err"
if $PY - "$TMP/r.csv" <<'PYEOF' 2>"$TMP/pyerr"
import csv, math, sys
T, d, r = 0.24757155405, 0.733277219979, 1000.0
wd = math.sqrt(1 - d * d) / T
worst = 0.0
for row in csv.DictReader(open(sys.argv[1])):
    t = float(row["t"]); w = float(row["omega"])
    worst = max(worst, abs(w - r * math.exp(-d * t / T) * math.sin(wd * t) / wd))
assert worst < 2e-4, worst
PYEOF
then pass "pt2: initial.omega_rate starts the fan accelerating (analytic)"; else fail "pt2 omega_rate" "$(cat "$TMP/pyerr")"; fi

# --- analyze ---------------------------------------------------------------------------
expect_exit "analyze floatshield exits 0" 0 "$LEV" analyze scenes/floatshield_hover.yaml
expect_grep "analyze: airspeed hover formula" 'sqrt(m g / B) + k_h y = 9.60135 m/s' "$TMP/out"
expect_grep "analyze: lag hover input" 'u_0 + a\* / k = 45' "$TMP/out"
expect_exit "analyze --paper refuses the airspeed law" 2 "$LEV" analyze scenes/floatshield_hover.yaml --paper
