# Bad --set syntax and other bad input at the command line: each must exit 2
# with exactly one message on stderr that names the key, leave no output file
# (nor a temporary one), and neither crash nor hang (every run under timeout).
. tests/cli/lib.sh

# bad_set NAME 'KEY=VALUE' 'TEXT' [KEY=VALUE]   TEXT must be in the one message;
# the optional last --set comes first (a good one, e.g. to choose input.type)
bad_set() {
    rm -f "$TMP/o.csv" "$TMP/o_ev.csv"
    timeout 20 "$LEV" run scenes/default.yaml --csv "$TMP/o.csv" --events "$TMP/o_ev.csv" \
        --set "${4:-duration=1}" --set "$2" >"$TMP/out" 2>"$TMP/err"
    rc=$?
    if [ "$rc" -ne 2 ]; then fail "$1: exit 2" "got $rc for --set '$2'" "$(head -c 400 "$TMP/err")"; return; fi
    if [ "$(wc -l <"$TMP/err")" -ne 1 ]; then fail "$1: one message" "$(head -c 600 "$TMP/err")"; return; fi
    if ! grep -qF -- "$3" "$TMP/err"; then fail "$1: message" "want '$3' in: $(cat "$TMP/err")"; return; fi
    if [ -e "$TMP/o.csv" ] || [ -e "$TMP/o_ev.csv" ] || ls "$TMP" | grep -q 'tmp-'; then
        fail "$1: no output file"; return
    fi
    pass "$1"
}

# --- syntax of KEY=VALUE ---------------------------------------------------------
bad_set "no '='"                 'novalue'              '--set novalue: expected KEY=VALUE'
bad_set "empty key"              '=5'                   '--set =5: empty key'
bad_set "empty value"            'duration='            '--set duration: missing value'
bad_set "double '='"             'duration==5'          '--set duration: must be a number (got =5)'
bad_set "empty path part"        'sphere..mass=1'       '--set sphere..mass: unknown key'
bad_set "leading dot"            '.mass=1'              '--set .mass: unknown key'
bad_set "trailing dot"           'sphere.=1'            '--set sphere.: unknown key'
bad_set "too deep"               'sphere.mass.x=1'      '--set sphere.mass.x: unknown key'
bad_set "keys are case-sensitive" 'DURATION=5'          '--set DURATION: unknown key'
bad_set "unknown key"            'sphere.colour=red'    '--set sphere.colour: unknown key'
bad_set "section given a scalar" 'sphere=5'             '--set sphere: must be a mapping of sphere.* keys'
bad_set "'=' inside the value"   'sphere=mass=1'        '--set sphere: must be a mapping'
bad_set "newline in the value"   'duration=5
dt=1'                                                   '--set duration: must be a number'
bad_set "control character"      "duration=$(printf '\001')" '--set duration: YAML syntax error'

# --- the value is YAML: broken flow, aliases, wrong node kinds ----------------------
bad_set "unclosed flow sequence" 'input.steps=[[0,1]'   '--set input.steps: YAML syntax error'
bad_set "undefined alias"        'duration=*x'          '--set duration: YAML syntax error: found undefined alias'
bad_set "anchor without a value" 'duration=&a'          '--set duration: must be a number (got null)'
bad_set "mapping for a number"   'duration=5: 6'        '--set duration: must be a number, not a mapping'
bad_set "block sequence"         'duration=- 5'         '--set duration: must be a number, not a sequence'
bad_set "flow sequence"          'duration=[5]'         '--set duration: must be a number, not a sequence'
bad_set "empty mapping"          'duration={}'          '--set duration: must be a number, not a mapping'
bad_set "quoted number"          'duration="5"'         '--set duration: must be a number, not a string'
bad_set "trailing words"         'duration=5 extra'     '--set duration: must be a number (got 5 extra)'

# --- values of every kind ------------------------------------------------------------
bad_set "NaN"                    'dt=nan'               '--set dt: must be a finite number'
bad_set "YAML .nan"              'gravity=.nan'         '--set gravity: must be a finite number'
bad_set "inf"                    'motor.k=inf'          '--set motor.k: must be a finite number'
bad_set "overflow"               'sphere.mass=1e999'    '--set sphere.mass: must be a finite number'
bad_set "huge mass"              'sphere.mass=1e300'    '--set sphere.mass: must be in [1e-09, 1000]'
bad_set "negative"               'motor.resistance=-1'  '--set motor.resistance: must be > 0'
bad_set "out of range"           'dt=1'                 '--set dt: must be in [1e-05, 0.01]'
bad_set "negative seed"          'seed=-1'              '--set seed: must be >= 0'
bad_set "seed >= 2^64"           'seed=18446744073709551616' '--set seed: must be < 2^64'
bad_set "integer key"            'render.width=abc'     '--set render.width: must be an integer'
bad_set "msaa choice"            'render.msaa=3'        '--set render.msaa: must be 0, 1, 2 or 4'
bad_set "bool"                   'input.repeat=maybe'   '--set input.repeat: must be true or false'
bad_set "choice"                 'input.type=warp'      '--set input.type: must be constant, steps'
bad_set "preset"                 'preset=lab'           '--set preset: unknown preset'
bad_set "hover typo"             'initial.omega=hover2' '--set initial.omega: must be a number or hover'
bad_set "list for volts"         'input.volts=[1]'      '--set input.volts: must be a number or hover, not a sequence'
bad_set "pairs as a scalar"      'input.steps=5'        '--set input.steps: must be a list of [t, V] pairs'
bad_set "pairs as a mapping"     'input.steps={a: 1}'   '--set input.steps: must be a list of [t, V] pairs'
bad_set "q too short"            'input.q=[1,2]'        '--set input.q: must have 4 or 5 entries'
bad_set "geometry"               'sphere.radius=0.03'   'sphere.radius'
bad_set "start above the cap"    'initial.y=2'          '--set initial.y: needs initial.y in'
bad_set "missing input file"     'input.file=/nonexistent/in.csv' "--set input.file: cannot read '/nonexistent/in.csv'" input.type=csv
bad_set "input file is a folder" 'input.file=tests'      "--set input.file: cannot read 'tests'" input.type=csv
bad_set "endless input file"     'input.file=/dev/zero' "/dev/zero:1: input.file: line longer than 4096 characters" input.type=csv
bad_set "malformed input csv"    'input.file=tests/bad_scenes/data/bad_number.csv' 'bad_number.csv:4: input.file: not a number' input.type=csv

long=$(head -c 5000 /dev/zero | tr '\0' k)
bad_set "5000-character key"     "$long=1"              "--set kkkk"
bad_set "5000-character value"   "duration=$long"       '--set duration: must be a number'

# --- the option itself ------------------------------------------------------------------
rm -f "$TMP/o.csv"
timeout 20 "$LEV" run scenes/default.yaml --csv "$TMP/o.csv" --set >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q -- '--set needs a value' "$TMP/err" && [ ! -e "$TMP/o.csv" ] &&
    pass "--set without its value" || fail "--set without its value" "exit $rc: $(cat "$TMP/err")"

set --
k=0; while [ $k -lt 300 ]; do set -- "$@" --set duration=1; k=$((k + 1)); done
timeout 20 "$LEV" run scenes/default.yaml --csv "$TMP/o.csv" "$@" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q -- '--set options' "$TMP/err" && [ ! -e "$TMP/o.csv" ] &&
    pass "too many --set options" || fail "too many --set options" "exit $rc: $(cat "$TMP/err")"

# A later good --set does not hide an earlier bad one.
timeout 20 "$LEV" run scenes/default.yaml --csv "$TMP/o.csv" --set sphere.mass=-1 --set sphere.mass=0.002 \
    >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q -- '--set sphere.mass' "$TMP/err" && [ ! -e "$TMP/o.csv" ] &&
    pass "first bad --set wins" || fail "first bad --set wins" "exit $rc: $(cat "$TMP/err")"

# --- the scene argument --------------------------------------------------------------------
timeout 20 "$LEV" run "$TMP" --csv "$TMP/o.csv" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q 'cannot read' "$TMP/err" && [ ! -e "$TMP/o.csv" ] &&
    pass "a folder as the scene" || fail "a folder as the scene" "exit $rc: $(cat "$TMP/err")"
timeout 20 "$LEV" run /dev/zero --csv "$TMP/o.csv" >"$TMP/out" 2>"$TMP/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q '/dev/zero: cannot read: larger than' "$TMP/err" && [ ! -e "$TMP/o.csv" ] &&
    pass "an endless scene (/dev/zero)" || fail "an endless scene (/dev/zero)" "exit $rc: $(cat "$TMP/err")"
printf 'duration: 5\n' >"$TMP/noread.yaml"; chmod 000 "$TMP/noread.yaml"
if [ "$(id -u)" -ne 0 ]; then
    timeout 20 "$LEV" run "$TMP/noread.yaml" --csv "$TMP/o.csv" >"$TMP/out" 2>"$TMP/err"; rc=$?
    [ "$rc" -eq 2 ] && grep -q 'noread.yaml: cannot read' "$TMP/err" && [ ! -e "$TMP/o.csv" ] &&
        pass "an unreadable scene" || fail "an unreadable scene" "exit $rc: $(cat "$TMP/err")"
fi    # (root reads it anyway: no check)
chmod 644 "$TMP/noread.yaml"

# --- absurd but valid parameters: a numerical blow-up exits 1 with the time, no crash --------
for s in fan.thrust_coeff=1e300 motor.k=1e300 disturbance.force_std=1e300 initial.vy=1e300; do
    timeout 20 "$LEV" run scenes/default.yaml --csv "$TMP/o.csv" --set "$s" >"$TMP/out" 2>"$TMP/err"; rc=$?
    [ "$rc" -eq 1 ] && grep -q 'blow-up at t = ' "$TMP/err" && [ ! -e "$TMP/o.csv" ] &&
        pass "blow-up exits 1: $s" || fail "blow-up exits 1: $s" "exit $rc: $(head -c 400 "$TMP/err")"
done
