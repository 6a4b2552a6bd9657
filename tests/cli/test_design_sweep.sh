# Design model vs plant in sweeps: a controller is
# designed on the nominal scene; samples: perturb the plant only (default),
# applies_to: both perturbs the controller's model too.
#
# The proof: a PD controller (ki = 0) holds the sphere where its
# feed-forward plus the proportional term equals the voltage the plant needs
# to hover: at steady state u = v0 + kp (r - y) = v*(m), so
#     y = r - (v*(m) - v0) / kp,
# with v*(m) the hover voltage of the true mass m and v0 the feed-forward.
# If v0 is the nominal (2 g) hover voltage, y moves with m as computed here
# from the paper's eq. 25 (independently of levitator); if the controller
# knew the true mass (v0 = v*(m)), y = r for every m.
. tests/cli/lib.sh
PY=/usr/bin/python3
mkdir -p "$TMP/s"
cat >"$TMP/s/pd.yaml" <<'EOF'
preset: paper
duration: 12
initial: {y: 0.2, omega: hover, i_a: hover}
input: {type: pid, kp: 3.14, ki: 0, kd: 1.86, d_filter: 0.005, sample_period: 0.01,
        setpoints: [[0, 0.2], [2, 0.4]]}
EOF
for scope in plant both; do
    printf 'scene: pd.yaml\nsamples: {count: 4, seed: 3, applies_to: %s, keys: {sphere.mass: {uniform: [0.0016, 0.0024]}}}\n' \
        "$scope" >"$TMP/s/$scope.yaml"
    expect_exit "sweep_mass_$scope" 0 timeout 120 "$LEV" sweep "$TMP/s/$scope.yaml" --out "$TMP/$scope" --jobs 2
done
# the default of samples: is plant
printf 'scene: pd.yaml\nsamples: {count: 4, seed: 3, keys: {sphere.mass: {uniform: [0.0016, 0.0024]}}}\n' >"$TMP/s/default.yaml"
expect_exit sweep_mass_default 0 timeout 120 "$LEV" sweep "$TMP/s/default.yaml" --out "$TMP/default" --jobs 2
# set: {applies_to: plant} does the same for a fixed value
printf 'scene: pd.yaml\nset: {applies_to: plant, sphere.mass: 0.0024}\n' >"$TMP/s/set_plant.yaml"
printf 'scene: pd.yaml\nset: {sphere.mass: 0.0024}\n' >"$TMP/s/set_both.yaml"
expect_exit sweep_set_plant 0 timeout 120 "$LEV" sweep "$TMP/s/set_plant.yaml" --out "$TMP/set_plant"
expect_exit sweep_set_both 0 timeout 120 "$LEV" sweep "$TMP/s/set_both.yaml" --out "$TMP/set_both"
printf 'scene: pd.yaml\nsamples: {count: 2, seed: 3, applies_to: design, keys: {sphere.mass: {uniform: [0.0016, 0.0024]}}}\n' >"$TMP/s/bad.yaml"
expect_exit sweep_applies_to_checked 2 "$LEV" sweep "$TMP/s/bad.yaml" --out "$TMP/bad"
expect_grep sweep_applies_to_message 'samples.applies_to: must be plant' "$TMP/err"

check() {   # NAME SUMMARY MODE(nominal|aware) [MASS]
    if $PY - "$2" "$3" "${4:-}" <<'EOF' >"$TMP/check" 2>&1
import csv, math, sys
def vh(m):   # paper eq. 25: C w^2 = m g (C fixed), i = b w / k, v = R i + k w
    L = 1e-3; R = 5800 * L; k = 3.8 * L; J = k / 4810.12; b = 2.3 * J; C = 4.12e-5 * 0.002
    w = math.sqrt(9.81 * m / C); return R * b * w / k + k * w
rows = list(csv.DictReader(open(sys.argv[1])))
v0 = vh(0.002); kp = 3.14; r = 0.4; worst = 0.0; spread = 0.0
for row in rows:
    m = float(row["sphere.mass"]) if "sphere.mass" in row else float(sys.argv[3])
    want = r - (vh(m) - v0) / kp if sys.argv[2] == "nominal" else r
    y = float(row["y.final"])
    worst = max(worst, abs(y - want)); spread = max(spread, abs(want - r))
    print("m = %.4f g: y.final %.6f m, expected %.6f m" % (m * 1e3, y, want))
sys.exit(0 if rows and worst < 2e-4 and (sys.argv[2] == "aware" or spread > 0.02) else 1)
EOF
    then pass "$1"; else fail "$1" "$(cat "$TMP/check")"; fi
}
check sweep_plant_only_uses_nominal_feedforward "$TMP/plant/summary.csv" nominal
check sweep_default_is_plant_only "$TMP/default/summary.csv" nominal
check sweep_both_controller_knows_mass "$TMP/both/summary.csv" aware
check sweep_set_plant_only "$TMP/set_plant/summary.csv" nominal 0.0024
check sweep_set_both "$TMP/set_both/summary.csv" aware 0.0024

# the scene pair: the same PID on a 2.4 g sphere, believing 2 g, sags at the start
# (its feed-forward is 0.31 V short until the integral takes it up); told the
# true mass (no design: section) it does not move
expect_exit heavy_scene_runs 0 "$LEV" run scenes/pid_mass_heavy.yaml --quiet --csv "$TMP/heavy.csv"
sed '/^design:/,$d' scenes/pid_mass_heavy.yaml >"$TMP/s/aware.yaml"
expect_exit aware_scene_runs 0 "$LEV" run "$TMP/s/aware.yaml" --quiet --csv "$TMP/aware.csv"
sag() { awk -F, 'NR > 1 && $1 < 4 { e = 0.2 - $5; if (e > m) m = e } END { printf "%.4f", m }' "$1"; }
h=$(sag "$TMP/heavy.csv"); a=$(sag "$TMP/aware.csv")
if [ "$(echo "$h > 0.05 && $a < 0.0005" | bc)" -eq 1 ]; then pass heavy_scene_sags_aware_does_not;
else fail heavy_scene_sags_aware_does_not "sag $h m (design 2 g) vs $a m (knows 2.4 g)"; fi
exit 0
