# Your own controller under hostile or careless use and the facts it
# receives (step, sample period, limits, hover point: ABI 2 and protocol 2):
# plugin paths, files that are
# not plugins, descriptors and children of external controllers, signals
# while waiting for an answer, malformed answers, ABI 1 and 2, protocol 1
# and 2.  Everything that could hang runs under `timeout`.
. tests/cli/lib.sh
ROOT=$(pwd)
LEVA=$ROOT/$LEV
PY=/usr/bin/python3
B=$(dirname "$LEV")
CC="cc -shared -fPIC -I$ROOT/include"

# the paper's hover voltage, computed here from eq. 25 (not by levitator):
# w* = sqrt(g m / C), i* = b w* / k, v* = R i* + k w*
VH=$($PY -c '
import math
L=1e-3; R=5800*L; k=3.8*L; J=k/4810.12; b=2.3*J; m=0.002; C=4.12e-5*m; g=9.81
w=math.sqrt(g*m/C); i=b*w/k; print(repr(R*i+k*w))')

# ---- a plugin path is a file path, never a name for the linker ----------------------
mkdir -p "$TMP/s"
cat >"$TMP/ok.c" <<'EOF'
#include "levitator/controller.h"
static int dummy;
static void *cr(double T, const char *p, char *e, size_t n) { (void)T; (void)p; (void)e; (void)n; return &dummy; }
static double st(void *s, const LevCtrlSample *x) { (void)s; (void)x; return 3.2; }
static void de(void *s) { (void)s; }
const LevCtrlPlugin *lev_controller_plugin(void) {
    static const LevCtrlPlugin p = {1, cr, st, de, 0};
    return &p; }
EOF
$CC -o "$TMP/s/ctrl.so" "$TMP/ok.c" || fail build_ok_plugin
plug_scene() {   # FILE LIBRARY
    cat >"$1" <<EOF
duration: 0.2
initial: {y: 0.2, omega: hover, i_a: hover}
input: {type: plugin, library: $2, setpoints: [[0, 0.2]]}
EOF
}
plug_scene "$TMP/s/libm.yaml" libm.so.6
plug_scene "$TMP/s/ctrl.yaml" ctrl.so
# the scene in the current folder: libm.so.6 is looked for there, not in the system's folders
expect_exit plugin_bare_name_not_searched 2 sh -c "cd '$TMP/s' && LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu '$LEVA' run libm.yaml --csv out.csv"
expect_grep plugin_bare_name_message 'libm.yaml: input.library: cannot load ./libm.so.6: no such file' "$TMP/err"
if [ ! -e "$TMP/s/out.csv" ]; then pass plugin_bare_name_writes_nothing; else fail plugin_bare_name_writes_nothing; fi
expect_exit plugin_bare_name_set_not_searched 2 sh -c "cd '$TMP/s' && '$LEVA' run ctrl.yaml --set input.library=libm.so.6"
expect_grep plugin_bare_name_set_message 'cannot load ./libm.so.6: no such file' "$TMP/err"
# the scene elsewhere: its folder is in front
expect_exit plugin_scene_folder 2 "$LEV" run "$TMP/s/libm.yaml"
expect_grep plugin_scene_folder_message "cannot load $TMP/s/libm.so.6: no such file" "$TMP/err"
# a plugin beside the scene loads, from the scene's folder and from anywhere
expect_exit plugin_beside_scene_loads 0 sh -c "cd '$TMP/s' && '$LEVA' run ctrl.yaml --quiet --csv ok.csv"
expect_exit plugin_beside_scene_loads_from_elsewhere 0 sh -c "cd / && '$LEVA' run '$TMP/s/ctrl.yaml' --quiet"
expect_exit plugin_dot_slash_set_loads 0 sh -c "cd '$TMP/s' && '$LEVA' run libm.yaml --quiet --set input.library=./ctrl.so"

# ---- files that are not plugins: exit 2 with a reason, never a signal ------------------
size=$(wc -c <"$TMP/s/ctrl.so")
head -c $((size / 3)) "$TMP/s/ctrl.so" >"$TMP/s/trunc.so"
head -c 100 "$TMP/s/ctrl.so" >"$TMP/s/tiny.so"
$PY -c 'print("not a plugin " * 20)' >"$TMP/s/text.so"
mkdir "$TMP/s/dir.so"
mkfifo "$TMP/s/fifo.so"
bad_plugin() {   # NAME FILE MESSAGE
    expect_exit "plugin_$1" 2 timeout 10 "$LEV" run "$TMP/s/ctrl.yaml" --set "input.library=$TMP/s/$2" --csv "$TMP/s/bad.csv"
    expect_grep "plugin_$1_message" "input.library: cannot load $TMP/s/$2: $3" "$TMP/err"
}
bad_plugin truncated_elf trunc.so 'truncated: segment'
bad_plugin tiny_elf tiny.so 'truncated or damaged: the program headers'
bad_plugin text_file text.so 'not an ELF file'
bad_plugin directory dir.so 'not a regular file'
bad_plugin fifo fifo.so 'not a regular file'
if [ ! -e "$TMP/s/bad.csv" ]; then pass plugin_bad_files_write_nothing; else fail plugin_bad_files_write_nothing; fi
# a variable named lev_controller_plugin (a data symbol) is refused, not called
cat >"$TMP/data.c" <<'EOF'
long lev_controller_plugin[8] = {2, 0, 0, 0};
EOF
$CC -o "$TMP/s/data.so" "$TMP/data.c" || fail build_data_plugin
expect_exit plugin_data_symbol 2 timeout 10 "$LEV" run "$TMP/s/ctrl.yaml" --set "input.library=$TMP/s/data.so"
expect_grep plugin_data_symbol_message 'data.so: lev_controller_plugin is a variable, not a function' "$TMP/err"

# ---- ABI 1 keeps working, ABI 2 receives the facts --------------------------------------
# an ABI 1 plugin as it was built before ABI 2: its own copy of the old struct (4 fields)
cat >"$TMP/abi1.c" <<'EOF'
#include <stddef.h>
#include <stdio.h>
typedef struct { double t, y, setpoint, v_prev; } Sample1;
typedef struct {
    int abi;
    void *(*create)(double, const char *, char *, size_t);
    double (*step)(void *, const Sample1 *);
    void (*destroy)(void *);
} Plugin1;
static double period;
static void *cr(double T, const char *p, char *e, size_t n) { (void)p; (void)e; (void)n; period = T; return &period; }
static double st(void *s, const Sample1 *x) { (void)s; return 3.0 + 100.0 * period + 0.0 * x->t; }
static void de(void *s) { (void)s; }
const Plugin1 *lev_controller_plugin(void) {
    static const Plugin1 p = {1, cr, st, de};
    return &p; }
EOF
$CC -o "$TMP/s/abi1.so" "$TMP/abi1.c" || fail build_abi1_plugin
expect_exit plugin_abi1_runs 0 "$LEV" run "$TMP/s/ctrl.yaml" --set "input.library=$TMP/s/abi1.so" --set input.sample_period=0.02 --csv "$TMP/abi1.csv"
# u = 3 + 100 T = 5 V with T = 0.02 s: the ABI 1 create got its period
if awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "u") c = i } NR > 2 && $c != 5 { bad = 1 } END { exit bad || !c }' "$TMP/abi1.csv";
then pass plugin_abi1_command; else fail plugin_abi1_command "$(sed -n '1,3p' "$TMP/abi1.csv")"; fi
# an ABI 2 plugin: create2 prints the facts it received
cat >"$TMP/abi2.c" <<'EOF'
#include "levitator/controller.h"
#include <stdio.h>
static double vh;
static void *cr2(const LevCtrlFacts *f, const char *p, char *e, size_t n) {
    (void)e; (void)n;
    fprintf(stderr, "facts size=%zu dt=%.17g T=%.17g v_max=%.17g i_max=%.17g v_hover=%.17g "
            "omega_hover=%.17g i_hover=%.17g setpoint=%.17g A31=%.17g B10=%.17g C2=%.17g params='%s'\n",
            f->size, f->dt, f->sample_period, f->v_max, f->i_max, f->v_hover, f->omega_hover,
            f->i_hover, f->setpoint, f->A[3][1], f->B[1][0], f->C[2], p);
    vh = f->v_hover;
    return &vh; }
static double st(void *s, const LevCtrlSample *x) { (void)x; return *(double *)s; }
static void de(void *s) { (void)s; }
const LevCtrlPlugin *lev_controller_plugin(void) {
    static const LevCtrlPlugin p = {LEV_CONTROLLER_ABI, 0, st, de, cr2};
    return &p; }
EOF
$CC -o "$TMP/s/abi2.so" "$TMP/abi2.c" || fail build_abi2_plugin
expect_exit plugin_abi2_runs 0 "$LEV" run "$TMP/s/ctrl.yaml" --set "input.library=$TMP/s/abi2.so" \
    --set 'input.params={u0: hover, vm: v_max, w: hover_omega, i: hover_current, step: dt}' --set input.sample_period=0.005
cp "$TMP/err" "$TMP/abi2.err"
"$LEV" analyze "$TMP/s/ctrl.yaml" --json >"$TMP/analyze.json" 2>/dev/null
if $PY - "$TMP/abi2.err" "$TMP/analyze.json" "$VH" <<'EOF'
import json, re, sys
text = open(sys.argv[1]).read()
f = dict(re.findall(r"(\w+)=([^ ']+)", text.split("params=")[0]))
params = dict(w.split("=") for w in re.search(r"params='([^']*)'", text).group(1).split())
a = json.load(open(sys.argv[2]))
vh = float(sys.argv[3])
ok = (abs(float(f["v_hover"]) - vh) < 1e-12 * vh and float(f["dt"]) == 1e-3
      and float(f["T"]) == 0.005 and float(f["v_max"]) == 9 and float(f["i_max"]) == 0
      and float(f["setpoint"]) == 0.2
      and float(f["A31"]) == a["A"][3][1] and float(f["B10"]) == a["B"][1][0] and float(f["C2"]) == a["C"][0][2]
      and float(params["u0"]) == float(f["v_hover"]) and float(params["vm"]) == 9
      and float(params["w"]) == float(f["omega_hover"]) and float(params["i"]) == float(f["i_hover"])
      and float(params["step"]) == 1e-3)
sys.exit(0 if ok else 1)
EOF
then pass plugin_abi2_facts_and_param_words; else fail plugin_abi2_facts_and_param_words "$(cat "$TMP/abi2.err")" "$(head -c 400 "$TMP/analyze.json")"; fi
expect_exit params_unknown_word 2 "$LEV" run "$TMP/s/ctrl.yaml" --set 'input.params={u0: hovering}'
expect_grep params_unknown_word_message 'input.params: u0: must be a finite number or one of hover' "$TMP/err"

# ---- external controllers -----------------------------------------------------------
cat >"$TMP/s/ctl.py" <<'EOF'
import os, sys, time
mode = sys.argv[1] if len(sys.argv) > 1 else ""
hello = sys.stdin.readline()
if mode == "hello":
    open("hello.txt", "w").write(hello)
if mode == "fds":
    fds = sorted(os.listdir("/proc/self/fd"), key=int)
    open("fds.txt", "w").write(" ".join(fds))
for n, line in enumerate(sys.stdin):
    if mode == "hang" and n == 3:
        time.sleep(600)
    if mode == "nul" and n == 3:
        sys.stdout.write("3.3\0junk\n")
    elif mode == "two" and n == 3:
        sys.stdout.write("3.2\n3.2\n")
    else:
        sys.stdout.write("3.2075\n")
    sys.stdout.flush()
EOF
ext_scene() {   # FILE DURATION COMMAND...
    f=$1; d=$2; shift 2
    printf 'duration: %s\ninitial: {y: 0.2, omega: hover, i_a: hover}\n' "$d" >"$f"
    printf 'input: {type: external, timeout: 30, setpoints: [[0, 0.2]], command: [%s]}\n' "$*" >>"$f"
}
# a NUL inside the answer and two answers to one sample are refused
ext_scene "$TMP/s/nul.yaml" 0.5 "$PY, ctl.py, nul"
expect_exit external_nul_answer 1 timeout 20 "$LEV" run "$TMP/s/nul.yaml" --csv "$TMP/s/nul.csv"
expect_grep external_nul_answer_message "answered '3.3\\\\0...' at t = 0.030000 s, not a finite voltage (a NUL byte" "$TMP/err"
ext_scene "$TMP/s/two.yaml" 0.5 "$PY, ctl.py, two"
expect_exit external_two_lines 1 timeout 20 "$LEV" run "$TMP/s/two.yaml" --csv "$TMP/s/two.csv"
expect_grep external_two_lines_message "sent more than one line for the sample before t = 0.0[34]0000 s" "$TMP/err"

# protocol 2 sends the facts, protocol 1 (the default) the old header
ext_scene "$TMP/s/hello.yaml" 0.1 "$PY, ctl.py, hello"
expect_exit external_protocol1 0 timeout 20 "$LEV" run "$TMP/s/hello.yaml" --quiet
if [ "$(cat "$TMP/s/hello.txt")" = "levitator-controller 1 sample_period=0.01 fields=t,y,setpoint,v_prev" ];
then pass external_protocol1_header; else fail external_protocol1_header "$(cat "$TMP/s/hello.txt")"; fi
expect_exit external_protocol2 0 timeout 20 "$LEV" run "$TMP/s/hello.yaml" --quiet --set input.protocol=2
if $PY - "$TMP/s/hello.txt" "$TMP/analyze.json" "$VH" <<'EOF'
import json, sys
w = open(sys.argv[1]).read().split()
f = dict(x.split("=", 1) for x in w[2:])
a = json.load(open(sys.argv[2]))
num = lambda s: [float(x) for x in s.split(",")]
A = num(f["A"]); B = num(f["B"]); C = num(f["C"]); D = num(f["D"])
ok = (w[:2] == ["levitator-controller", "2"] and f["fields"] == "t,y,setpoint,v_prev"
      and float(f["sample_period"]) == 0.01 and float(f["dt"]) == 1e-3 and float(f["v_max"]) == 9
      and abs(float(f["v_hover"]) - float(sys.argv[3])) < 1e-12 * float(sys.argv[3])
      and A == [x for r in a["A"] for x in r] and B == [x for r in a["B"] for x in r]
      and C == a["C"][0] and len(D) == 2)
sys.exit(0 if ok else 1)
EOF
then pass external_protocol2_facts; else fail external_protocol2_facts "$(cat "$TMP/s/hello.txt")"; fi
expect_exit external_protocol_3_refused 2 "$LEV" run "$TMP/s/hello.yaml" --set input.protocol=3

# no descriptor of ours reaches the controller (run and sweep's worker pool)
ext_scene "$TMP/s/fds.yaml" 0.1 "$PY, ctl.py, fds"
expect_exit external_fds_run 0 timeout 20 "$LEV" run "$TMP/s/fds.yaml" --quiet --csv "$TMP/s/fds.csv"
# 0 1 2 and the one os.listdir opened
if [ "$(cat "$TMP/s/fds.txt")" = "0 1 2 3" ]; then pass external_fds_run_only_stdio;
else fail external_fds_run_only_stdio "$(cat "$TMP/s/fds.txt")"; fi
printf 'scene: fds.yaml\nseeds: [1, 2]\n' >"$TMP/s/fds_sweep.yaml"
rm -f "$TMP/s/fds.txt"
expect_exit external_fds_sweep 0 timeout 60 "$LEV" sweep "$TMP/s/fds_sweep.yaml" --out "$TMP/fds_out" --jobs 2
if [ "$(cat "$TMP/s/fds.txt")" = "0 1 2 3" ]; then pass external_fds_sweep_only_stdio;
else fail external_fds_sweep_only_stdio "$(cat "$TMP/s/fds.txt")"; fi

# a controller's background child neither holds the run nor outlives it
cat >"$TMP/s/bg.sh" <<'EOF'
sleep 25 &
echo $! >>bg.pids
exec /usr/bin/python3 ctl.py
EOF
ext_scene "$TMP/s/bg.yaml" 0.2 "sh, bg.sh"
printf 'scene: bg.yaml\nseeds: [1, 2, 3]\n' >"$TMP/s/bg_sweep.yaml"
bg_gone() {   # NAME: every sleep the controllers started has ended
    sleep 0.3
    alive=""
    for p in $(cat "$TMP/s/bg.pids" 2>/dev/null); do
        if kill -0 "$p" 2>/dev/null && grep -q sleep "/proc/$p/cmdline" 2>/dev/null; then alive="$alive $p"; fi
    done
    if [ -s "$TMP/s/bg.pids" ] && [ -z "$alive" ]; then pass "$1"; else fail "$1" "alive:$alive" "$(cat "$TMP/s/bg.pids" 2>/dev/null)"; fi
    rm -f "$TMP/s/bg.pids"
}
expect_exit external_bg_child_run 0 timeout 10 "$LEV" run "$TMP/s/bg.yaml" --quiet --csv "$TMP/s/bg.csv"
bg_gone external_bg_child_run_ended
expect_exit external_bg_child_test 0 timeout 10 "$LEV" test "$TMP/s/bg.yaml" --jobs 2
bg_gone external_bg_child_test_ended
expect_exit external_bg_child_sweep 0 timeout 10 "$LEV" sweep "$TMP/s/bg_sweep.yaml" --out "$TMP/bg_out" --jobs 2
bg_gone external_bg_child_sweep_ended

# SIGINT / SIGTERM while waiting for a slow controller end the run at once
ext_scene "$TMP/s/hang.yaml" 5 "$PY, ctl.py, hang"
for sig in INT TERM; do
    want=$([ $sig = INT ] && echo 130 || echo 143)
    rm -f "$TMP/s/hang.csv"
    timeout 40 "$LEV" run "$TMP/s/hang.yaml" --quiet --csv "$TMP/s/hang.csv" 2>"$TMP/hang.err" &
    lpid=$!
    sleep 1.5
    t0=$(date +%s.%N)
    kill -$sig "$lpid"
    wait "$lpid"; rc=$?
    dt=$(echo "$(date +%s.%N) - $t0" | bc)
    if [ "$rc" -eq "$want" ]; then pass "external_wait_sig$sig"; else fail "external_wait_sig$sig" "exit $rc after $dt s" "$(cat "$TMP/hang.err")"; fi
    # at once: well before input.timeout = 30 s (no timed assertion beyond "not the timeout")
    if [ "$(echo "$dt < 10" | bc)" -eq 1 ]; then pass "external_wait_sig${sig}_prompt"; else fail "external_wait_sig${sig}_prompt" "$dt s"; fi
    # the outputs are whole and hold the samples before the wait: the
    # controller hangs on the sample at t = 0.03 s, so the last row whose
    # voltage is known is t = 0.029 s
    last=$(tail -n 1 "$TMP/s/hang.csv" 2>/dev/null | cut -d, -f1)
    if [ -s "$TMP/s/hang.csv" ] && [ "$(tail -c 1 "$TMP/s/hang.csv" | od -An -c | tr -d ' ')" = '\n' ] && [ "$last" = "0.0290000" ];
    then pass "external_wait_sig${sig}_csv_whole"; else fail "external_wait_sig${sig}_csv_whole" "last t '$last'"; fi
done
# ...and in a sweep, whose workers wait for their controllers
printf 'scene: hang.yaml\nseeds: [1, 2]\n' >"$TMP/s/hang_sweep.yaml"
timeout 40 "$LEV" sweep "$TMP/s/hang_sweep.yaml" --out "$TMP/hang_out" --jobs 2 >/dev/null 2>"$TMP/hang.err" &
lpid=$!
sleep 2
t0=$(date +%s.%N)
kill -INT "$lpid"
wait "$lpid"; rc=$?
dt=$(echo "$(date +%s.%N) - $t0" | bc)
if [ "$rc" -eq 130 ] && [ "$(echo "$dt < 10" | bc)" -eq 1 ]; then pass external_wait_sweep_sigint;
else fail external_wait_sweep_sigint "exit $rc after $dt s" "$(cat "$TMP/hang.err")"; fi
sleep 0.5
if ! pgrep -f "ctl.py hang" >/dev/null; then pass external_wait_controllers_ended;
else fail external_wait_controllers_ended "$(pgrep -af "ctl.py hang")"; fi
exit 0
