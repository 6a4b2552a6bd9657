#!/bin/sh
# The run summary's saturation line says what the scene's actuator has: the
# DC motor a voltage and a current limit, the PT2 motor (no armature current)
# a voltage limit only, the lag actuator an input (u, %) limit only.  Each
# scene is made to saturate (a limit below its input) so the counts are not 0.
. "$(dirname "$0")/lib.sh"
T="timeout 120"
sat() {   # NAME SCENE PATTERN SET...
    name=$1 scene=$2 pat=$3
    shift 3
    $T "$LEV" run "$scene" --set duration=2 "$@" 2>"$TMP/err" >/dev/null
    line=$(grep '^  saturated ' "$TMP/err")
    if printf '%s\n' "$line" | grep -Eq "$pat"; then pass "$name"; else fail "$name" "$line"; fi
}
# the default scene's 3.8 V lift against a 3 V supply
sat "dc: voltage and current" scenes/default.yaml \
    '^  saturated    voltage [0-9.]+ s \([1-9][0-9]*\), current [0-9.]+ s \([0-9]+\)$' \
    --set motor.v_max=3
# balltube_tud_pulse's 8 V pulse against a 6 V supply
sat "pt2: voltage only" scenes/balltube_tud_pulse.yaml \
    '^  saturated    voltage [0-9.]+ s \([1-9][0-9]*\)$' --set motor.v_max=6
# floatshield_pulse's 48 % against a 45 % input range
sat "lag: input only" scenes/floatshield_pulse.yaml \
    '^  saturated    input [0-9.]+ s \([1-9][0-9]*\)$' --set motor.v_max=45
