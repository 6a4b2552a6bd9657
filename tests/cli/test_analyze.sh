#!/bin/sh
# levitator analyze / identify / plot / run --model: exit codes, JSON contract,
# numbers checked against closed forms computed here (python3).
. "$(dirname "$0")/lib.sh"
SCENE=scenes/paper_pulse.yaml
PY=python3

expect_exit analyze_json_ok 0 "$LEV" analyze "$SCENE" --json
cp "$TMP/out" "$TMP/correct.json"
expect_exit analyze_paper_json_ok 0 "$LEV" analyze "$SCENE" --json --paper
cp "$TMP/out" "$TMP/paper.json"

# every contract key (docs/design.md, "Interface contract"), valid JSON, no NaN
check_keys='
import json, sys, math
d = json.load(open(sys.argv[1]), parse_constant=lambda c: sys.exit("non-JSON constant " + c))
for k in ("omega", "i_a", "v"): assert isinstance(d["equilibrium"][k], float), k
for k, shape in (("A", (4, 4)), ("B", (4, 2)), ("C", (1, 4)), ("D", (1, 2))):
    assert len(d[k]) == shape[0] and all(len(r) == shape[1] for r in d[k]), k
assert isinstance(d["tf"]["num"], list) and len(d["tf"]["den"]) == 5
for r in d["poles"] + d["zeros"]: assert set(r) >= {"re", "im"}
for k in ("controllability", "observability", "output_controllability"): assert isinstance(d["rank"][k], int), k
for k in ("gain", "gain_crossover", "phase_deg", "phase_crossover"): assert k in d["margins"], k
'
if $PY -c "$check_keys" "$TMP/correct.json" 2>"$TMP/pyerr" && $PY -c "$check_keys" "$TMP/paper.json" 2>>"$TMP/pyerr"; then
    pass analyze_json_contract_keys
else
    fail analyze_json_contract_keys "$(cat "$TMP/pyerr")"
fi

# closed forms: w* = sqrt(g m / C), num = (1/L)(k/J)(2 C w*/m) with the paper preset
if $PY - "$TMP/correct.json" "$TMP/paper.json" <<'PYEOF' 2>"$TMP/pyerr"
import json, sys, math
c = json.load(open(sys.argv[1])); p = json.load(open(sys.argv[2]))
L = 1e-3; R = 5.8; k = 3.8e-3; J = k / 4810.12; b = 2.3 * J; m = 0.002; C = 4.12e-5 * m; g = 9.81
w = math.sqrt(g * m / C)
assert abs(c["equilibrium"]["omega"] - w) < 1e-9 * w
assert abs(c["equilibrium"]["v"] - (R * b * w / k + k * w)) < 1e-9
num = (1 / L) * (k / J) * (2 * C * w / m)
assert len(c["tf"]["num"]) == 1 and abs(c["tf"]["num"][0] - num) < 1e-9 * num
assert c["rank"] == {**c["rank"], "controllability": 4, "observability": 4, "output_controllability": 1}
assert c["margins"]["gain"] is None and c["margins"]["phase_crossover"] is None
assert c["margins"]["phase_deg"] < 0
assert abs(p["tf"]["num"][0] - 166430) < 10
assert p["margins"]["gain"] > 1 and p["margins"]["phase_deg"] > 0
assert [r["re"] for r in c["poles"]][:2] == [0, 0]
PYEOF
then pass analyze_json_closed_forms; else fail analyze_json_closed_forms "$(cat "$TMP/pyerr")"; fi

expect_exit analyze_text_ok 0 "$LEV" analyze "$SCENE"
expect_grep analyze_text_names_paper_slope '419.9' "$TMP/out"
expect_grep analyze_text_names_damping '11.2295' "$TMP/out"
expect_grep analyze_text_verdict 'Verdict, correct: open loop unstable' "$TMP/out"

expect_exit analyze_missing_scene 2 "$LEV" analyze "$TMP/nope.yaml"
expect_exit analyze_bad_set 2 "$LEV" analyze "$SCENE" --set motor.resistance=abc
expect_grep analyze_bad_set_names_key 'motor.resistance' "$TMP/err"
expect_exit analyze_bad_option 2 "$LEV" analyze "$SCENE" --bogus
expect_exit analyze_no_hover 2 "$LEV" analyze "$SCENE" --set fan.thrust_coeff=0
expect_grep analyze_no_hover_names_key 'paper_pulse.yaml: fan.thrust_coeff:' "$TMP/err"
expect_exit analyze_help 0 "$LEV" analyze --help
expect_exit identify_missing_file 2 "$LEV" identify "$TMP/nope.csv"
expect_grep identify_missing_file_names_it 'nope.csv' "$TMP/err"

expect_exit analyze_plots 0 "$LEV" analyze "$SCENE" --bode "$TMP/bode.png" --rlocus "$TMP/rl.png"
if [ "$(head -c 4 "$TMP/bode.png" | od -An -c | tr -d ' ')" = "211PNG" ] && [ -s "$TMP/rl.png" ] \
   && [ ! -e "$TMP/bode.png.tmp" ]; then pass analyze_plots_png; else fail analyze_plots_png; fi

# identify: the fit through the origin is sum(w e) / sum(w^2) of the shipped table
expect_exit identify_json_ok 0 "$LEV" identify --json
if $PY - "$TMP/out" data/paper_motor.csv <<'PYEOF' 2>"$TMP/pyerr"
import json, sys, csv
d = json.load(open(sys.argv[1]))
rows = [r for r in csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#"))]
w = [float(r["speed"]) for r in rows]; e = [float(r["back_emf"]) for r in rows]
kv = sum(a * b for a, b in zip(w, e)) / sum(a * a for a in w)
assert abs(d["kv_origin"]["slope"] - kv) < 1e-12 * kv, (d["kv_origin"]["slope"], kv)
assert abs(d["k"] - kv) < 1e-12 * kv and d["n"] == len(rows) == 9
PYEOF
then pass identify_json_normal_equation; else fail identify_json_normal_equation "$(cat "$TMP/pyerr")"; fi
expect_exit identify_text_ok 0 "$LEV" identify --intercept
expect_grep identify_scene_fragment 'viscous_friction:' "$TMP/out"
printf 'voltage,current,speed,back_emf\n1,0.1,100,0.3\n2,0.2,abc,0.6\n' >"$TMP/bad.csv"
expect_exit identify_bad_csv 2 "$LEV" identify "$TMP/bad.csv"
expect_grep identify_bad_csv_message "bad.csv:3: speed:" "$TMP/err"
printf 'voltage,current,back_emf\n1,0.1,0.3\n' >"$TMP/nocol.csv"
expect_exit identify_missing_column 2 "$LEV" identify "$TMP/nocol.csv"
expect_exit identify_plots 0 "$LEV" identify --plot "$TMP/fit.png" --spinup "$TMP/spin.png"
# no back_emf column: E_a = v - R i (the steady armature equation) with the
# R given; the fit through the origin is then sum(w (v - R i)) / sum(w^2)
grep -v '^#' data/paper_motor.csv | cut -d, -f1-3 >"$TMP/nobemf.csv"
expect_exit identify_no_back_emf 0 "$LEV" identify "$TMP/nobemf.csv" --resistance 7.5 --json
if $PY - "$TMP/out" "$TMP/nobemf.csv" <<'PYEOF' 2>"$TMP/pyerr"
import json, sys, csv
d = json.load(open(sys.argv[1]))
rows = list(csv.DictReader(open(sys.argv[2])))
R = 7.5
w = [float(r["speed"]) for r in rows]
e = [float(r["voltage"]) - R * float(r["current"]) for r in rows]
kv = sum(a * b for a, b in zip(w, e)) / sum(a * a for a in w)
assert "back_emf" not in rows[0]
assert abs(d["k"] - kv) < 1e-12 * abs(kv) and d["resistance"] == R, (d["k"], kv)
PYEOF
then pass identify_no_back_emf_from_v_minus_Ri; else fail identify_no_back_emf_from_v_minus_Ri "$(cat "$TMP/pyerr")"; fi

# run --model linear|paper-linear: same CSV columns; plot overlays them
expect_exit run_linear_ok 0 "$LEV" run "$SCENE" --model linear --csv "$TMP/lin.csv" --quiet
expect_exit run_paper_linear_ok 0 "$LEV" run "$SCENE" --model paper-linear --csv "$TMP/pl.csv" --quiet
if head -n 1 "$TMP/lin.csv" | grep -q '^t,v,i_a,omega,y,vy'; then pass run_linear_columns; else fail run_linear_columns; fi
expect_exit run_bad_model 2 "$LEV" run "$SCENE" --model quadratic
expect_exit plot_ok 0 "$LEV" plot "$TMP/lin.csv" "$TMP/pl.csv" --out "$TMP/runs.png" --labels a,b
if [ -s "$TMP/runs.png" ]; then pass plot_png; else fail plot_png; fi
expect_exit plot_no_out 2 "$LEV" plot "$TMP/lin.csv"
expect_exit plot_bad_csv 2 "$LEV" plot "$TMP/bad.csv" --out "$TMP/x.png"
if [ ! -e "$TMP/x.png" ]; then pass plot_bad_csv_no_file; else fail plot_bad_csv_no_file; fi

# analyze --json: the input columns named, the margins' frequencies checked
# against |G| = 1 and arg G = -180 deg computed here, the ZOH discrete model
# for --sample-period (Ad = e^{AT} checked by a Taylor series here), FloatShield's law
expect_exit analyze_tud_json 0 "$LEV" analyze scenes/balltube_tud_hover.yaml --json --sample-period 0.02
cp "$TMP/out" "$TMP/tud.json"
expect_exit analyze_floatshield_json 0 "$LEV" analyze scenes/floatshield_hover.yaml --json --set fan.height_decay=5
cp "$TMP/out" "$TMP/fs.json"
if $PY - "$TMP/tud.json" "$TMP/fs.json" <<'PYEOF' 2>"$TMP/pyerr"
import json, sys, cmath, math
d = json.load(open(sys.argv[1])); fs = json.load(open(sys.argv[2]))
assert d["inputs"] == ["voltage", "gravity"] and d["input_units"] == ["V", "m/s^2"], d["inputs"]
def G(tf, w):
    s = 1j * w
    ev = lambda c: sum(a * s ** (len(c) - 1 - i) for i, a in enumerate(c))
    return ev(tf["num"]) / ev(tf["den"])
m = d["margins"]
g = G(d["tf"], m["gain_crossover"]); assert abs(abs(g) - 1) < 1e-9, abs(g)
g = G(d["tf"], m["phase_crossover"]); assert abs(abs(cmath.phase(g)) - math.pi) < 1e-9
assert abs(1 / abs(g) - m["gain"]) < 1e-9 * m["gain"]
assert m["wgc"] == m["gain_crossover"] == m["phase_margin_frequency"]
assert m["wpc"] == m["phase_crossover"] == m["gain_margin_frequency"]
# e^{A T} and int_0^T e^{A s} ds B by their Taylor series (sum (A T)^k / k!)
A = d["A"]; B = d["B"]; T = d["discrete"]["sample_period"]; assert T == 0.02
n = 4
Ad = [[float(i == j) for j in range(n)] for i in range(n)]; S = [[T * float(i == j) for j in range(n)] for i in range(n)]
P = [[float(i == j) for j in range(n)] for i in range(n)]
for k in range(1, 60):
    P = [[sum(P[i][l] * A[l][j] for l in range(n)) * T / k for j in range(n)] for i in range(n)]
    for i in range(n):
        for j in range(n):
            Ad[i][j] += P[i][j]; S[i][j] += P[i][j] * T / (k + 1)
Bd = [[sum(S[i][l] * B[l][u] for l in range(n)) for u in range(2)] for i in range(n)]
for i in range(n):
    for j in range(n): assert abs(Ad[i][j] - d["discrete"]["Ad"][i][j]) < 1e-10 * (1 + abs(Ad[i][j])), (i, j)
    for u in range(2): assert abs(Bd[i][u] - d["discrete"]["Bd"][i][u]) < 1e-10 * (1 + abs(Bd[i][u])), (i, u)
assert "discrete" not in fs
assert fs["inputs"] == ["input", "gravity"] and fs["states"] == ["unused", "airspeed", "y", "vy"]
assert fs["rank"]["order"] == 3 and len(fs["tf"]["den"]) == 4 and len(fs["poles"]) == 3
assert fs["equilibrium"]["y"] == 0.127 and all(p["re"] < 0 for p in fs["poles"])
PYEOF
then pass analyze_json_inputs_margins_discrete; else fail analyze_json_inputs_margins_discrete "$(cat "$TMP/pyerr")"; fi
expect_exit analyze_bad_sample_period 2 "$LEV" analyze "$SCENE" --sample-period -1
expect_grep analyze_bad_sample_period_message 'sample-period' "$TMP/err"
expect_exit analyze_text_discrete 0 "$LEV" analyze scenes/floatshield_hover.yaml --sample-period 0.025
expect_grep analyze_text_discrete_rows 'Zero-order-hold discrete model' "$TMP/out"
# the proportional-feedback verdict of a third-order plant (floatshield: lag
# and airspeed, G = b0 / (s^3 + a2 s^2 + a1 s)) against Routh-Hurwitz: stable
# for K < a2 a1 / b0; the verdict names the largest stable K of its grid (20
# points a decade), so within one grid step below the bound, and the same
# every run (it read past the closed-loop roots of a third-order model)
"$LEV" analyze scenes/floatshield_hover.yaml --json >"$TMP/fs.json" 2>"$TMP/err"
if python3 - "$TMP/fs.json" <<'P' >"$TMP/chk" 2>&1
import json, re, sys
d = json.load(open(sys.argv[1]))
den, num = d["tf"]["den"], d["tf"]["num"]
assert len(den) == 4 and den[3] == 0 and len(num) == 1, (den, num)
bound = den[1] * den[2] / (den[0] * num[0])
k = float(re.search(r"stable for 0 < K < about ([0-9.e+-]+)", d["verdict"]).group(1))
print("verdict K", k, "Routh bound", bound)
assert bound / 10 ** 0.05 * 0.999 <= k <= bound * 1.001, (k, bound)
P
then pass "analyze: third-order verdict within a grid step of Routh-Hurwitz ($(tail -n 1 "$TMP/chk"))"
else fail "analyze: third-order verdict" "$(cat "$TMP/chk")"; fi
v1=$("$LEV" analyze scenes/floatshield_hover.yaml | grep Verdict)
v2=$("$LEV" analyze scenes/floatshield_hover.yaml | grep Verdict)
v3=$("$LEV" analyze scenes/floatshield_hover.yaml | grep Verdict)
[ "$v1" = "$v2" ] && [ "$v2" = "$v3" ] && pass "analyze: the verdict is the same every run" || fail "analyze: verdict differs" "$v1 / $v2 / $v3"
