# levitator under hostile input, the batch layer (sweep, test, report):
# empty names, links planted in the output
# folder, outputs naming inputs, the case-count check, resume against stale
# or broken cases, bounded readers, golden images, well-formed XML/JSON/HTML
# whatever bytes the names hold; failing expectations (exit 3) and shards
# sharing one output folder.  Every command under `timeout`: a hang is a
# failure.  Each check fails on a binary without the behaviour it checks.
. tests/cli/lib.sh
PY=/usr/bin/python3
T="timeout -k 5"
cd "$TMP" || exit 1
LEV_ABS=$(cd "$OLDPWD" && cd "$(dirname "$LEV")" && pwd)/$(basename "$LEV")
LEV=$LEV_ABS
REPO=$OLDPWD
# a scene of 0.3 s: the sphere on the grille below the hover voltage, lifted above it
cat >s.yaml <<'YAML'
preset: paper
duration: 0.3
dt: 0.001
input: {type: constant, volts: 3.0}
YAML
cat >g.yaml <<'YAML'
scene: s.yaml
outputs: [csv]
grid:
  input.volts: [3.0, 9.0]
YAML
echo precious >victim

# ---- an empty output name is a usage error ----------------------------------
expect_exit "sweep --out '' is exit 2" 2 $T 60 "$LEV" sweep g.yaml --out ''
expect_exit "sweep --collect --out '' is exit 2" 2 $T 60 "$LEV" sweep g.yaml --collect --out ''
mkdir -p E && expect_exit "report --out '' is exit 2" 2 $T 60 "$LEV" report E --out ''
expect_exit "test --junit '' is exit 2" 2 $T 60 "$LEV" test s.yaml --junit ''

# ---- links planted inside the output folder are never written through ----------
mkdir -p L/cases/0 victimdir
ln -s ../../../victim L/cases/0/run.csv
$T 120 "$LEV" sweep g.yaml --out L -q 2>err
[ "$(cat victim)" = precious ] && [ -f L/cases/0/run.csv ] && [ ! -L L/cases/0/run.csv ] &&
    pass "sweep replaces a linked DIR/cases/K/run.csv, the file it named kept" ||
    fail "sweep replaces a linked DIR/cases/K/run.csv, the file it named kept" "$(cat victim)" "$(ls -la L/cases/0)"
rm -f L/cases/0/detail.js && ln -s ../../../victim L/cases/0/detail.js
$T 60 "$LEV" report L 2>err
[ "$(cat victim)" = precious ] && [ ! -L L/cases/0/detail.js ] &&
    pass "report replaces a linked detail.js, the file it named kept" ||
    fail "report replaces a linked detail.js, the file it named kept" "$(head -c 100 victim)"
rm -rf L/cases/1 && ln -s ../../victimdir L/cases/1
$T 120 "$LEV" sweep g.yaml --out L -q 2>err
[ -z "$(ls victimdir)" ] && grep -q "cases/1: a symbolic link" err &&
    pass "sweep never writes through a linked DIR/cases/K" ||
    fail "sweep never writes through a linked DIR/cases/K" "$(ls victimdir)" "$(cat err)"
rm -f L/cases/1

# ---- outputs never replace inputs --------------------------------------------
cp s.yaml t.yaml
expect_exit "test --junit naming the scene is exit 2" 2 $T 60 "$LEV" test t.yaml --junit t.yaml
expect_exit "test --report ./SCENE is exit 2" 2 $T 60 "$LEV" test t.yaml --report ./t.yaml
ln -s t.yaml tlink
expect_exit "test --summary naming a link to the scene is exit 2" 2 $T 60 "$LEV" test t.yaml --summary tlink
cmp -s s.yaml t.yaml && pass "the scene is untouched" || fail "the scene is untouched"
expect_exit "test --junit x.xml --summary ./x.xml is exit 2" 2 $T 60 "$LEV" test t.yaml --junit x.xml --summary ./x.xml
mkdir -p D && cp g.yaml D/sweep.json && cp s.yaml D/s.yaml
expect_exit "sweep D/sweep.json --out D is exit 2" 2 $T 60 "$LEV" sweep D/sweep.json --out D
cmp -s g.yaml D/sweep.json && pass "the sweep file is untouched" || fail "the sweep file is untouched"
expect_exit "report --out DIR/sweep.json is exit 2" 2 $T 60 "$LEV" report L --out L/sweep.json
cp L/cases/0/summary.json sum0
expect_exit "report --out a case's summary.json is exit 2" 2 $T 60 "$LEV" report L --out L/cases/0/summary.json
cmp -s sum0 L/cases/0/summary.json && pass "the case summary is untouched" || fail "the case summary is untouched"

# ---- JSON in <script> escaped, valid UTF-8 everywhere ------------------
cp "$REPO/tests/golden/mid_tube.png" 'a<!--<script>.png'
cat >html.yaml <<'YAML'
preset: paper
duration: 0.3
dt: 0.001
input: {type: constant, volts: 3.0}
expect:
  - y.max < 1
  - snapshot 0.1 matches a<!--<script>.png psnr >= 30
YAML
$T 120 "$LEV" test html.yaml --report r.html >out 2>err
if $PY - r.html <<'PYEOF'
import re, sys
h = open(sys.argv[1], encoding="utf-8").read()
assert "<!--" not in h, "a raw <!-- in the page"
blocks = re.findall(r'<script[^>]*type="application/json"[^>]*>(.*?)</script>', h, re.S)
assert blocks, "no JSON block"
for b in blocks:
    assert "<" not in b and ">" not in b, b[:200]
import json
for b in blocks:
    json.loads(b)
PYEOF
then pass "report: the JSON block holds no raw <, > (the golden's name escaped)"; else fail "report: the JSON block holds no raw <, > (the golden's name escaped)"; fi
# names with byte 0xff, U+FFFE and a lone surrogate
for n in "$(printf 'bad\377name')" "$(printf 'nc\357\277\276x')" "$(printf 'ls\355\240\200x')"; do
    cp s.yaml "$n.yaml"
done
$T 120 "$LEV" test "$(printf 'bad\377name').yaml" "$(printf 'nc\357\277\276x').yaml" \
    "$(printf 'ls\355\240\200x').yaml" --junit j.xml --summary j.json --report j.html >out 2>err
if $PY - <<'PYEOF'
import json, xml.dom.minidom
raw = open("j.xml", "rb").read()
raw.decode("utf-8")            # strict: valid UTF-8
xml.dom.minidom.parseString(raw)
s = open("j.json", "rb").read().decode("utf-8")
json.loads(s)
open("j.html", "rb").read().decode("utf-8")
PYEOF
then pass "JUnit XML, summary JSON and report HTML are valid UTF-8 and well-formed"; else fail "JUnit XML, summary JSON and report HTML are valid UTF-8 and well-formed" "$(cat err | head -5)"; fi

# ---- one case-count check, before anything is created ----------------------------
cat >big.yaml <<'YAML'
scene: s.yaml
seeds: {from: 1, count: 100000000}
samples: {count: 100, seed: 1, keys: {sphere.mass: {uniform: [0.0018, 0.0022]}}}
YAML
expect_exit "10^10 cases is exit 2" 2 $T 30 "$LEV" sweep big.yaml --out BIG
grep -q "100 samples x 100000000 seeds = 10000000000 cases" "$TMP/err" && [ ! -e BIG ] &&
    pass "the product is named and nothing is created" || fail "the product is named and nothing is created" "$(cat "$TMP/err")"
sed 's/count: 100, seed/count: 100000000, seed/' big.yaml >big2.yaml
expect_exit "--list of 10^16 cases is exit 2 at once" 2 $T 30 "$LEV" sweep big2.yaml --out BIG --list

# ---- resume checks the recorded inputs --------------------------------------------
cat >r.yaml <<'YAML'
scene: s.yaml
grid:
  input.volts: [3.0, 9.0]
YAML
$T 120 "$LEV" sweep r.yaml --out R -q 2>/dev/null
sed -i 's/\[3.0, 9.0\]/[9.0, 3.0]/' r.yaml
$T 120 "$LEV" sweep r.yaml --out R -q 2>/dev/null
$T 120 "$LEV" sweep r.yaml --out FRESH -q 2>/dev/null
if $PY - R/summary.csv FRESH/summary.csv <<'PYEOF'
import csv, sys
a = {r["input.volts"]: float(r["y.max"]) for r in csv.DictReader(open(sys.argv[1]))}
b = {r["input.volts"]: float(r["y.max"]) for r in csv.DictReader(open(sys.argv[2]))}
assert a == b, (a, b)
assert b["9.0"] > b["3.0"], b     # 9 V lifts the sphere, 3 V does not
PYEOF
then pass "resume after reordering the grid labels every result right"; else fail "resume after reordering the grid labels every result right" "$(cat R/summary.csv | cut -c1-80)"; fi

# ---- a run-time error or a truncated summary is not finished; temporaries go ----------
head -c 100 R/cases/0/summary.json >t && mv t R/cases/0/summary.json
$PY -c "
import json; p='R/cases/1/summary.json'; s=json.load(open(p)); s['verdict']='error'; s['ok']=False
json.dump(s, open(p, 'w'))"
: >R/cases/0/run.csv.tmp-AbC123
$T 120 "$LEV" sweep r.yaml --out R 2>err
grep -q "2 cases run" err && pass "a truncated and an error summary are run again" || fail "a truncated and an error summary are run again" "$(cat err)"
[ ! -e R/cases/0/run.csv.tmp-AbC123 ] && pass "a killed run's temporary is removed" || fail "a killed run's temporary is removed"

# ---- bounded readers ---------------------------------------------------------
$PY -c "print('scene: s.yaml\nset: {duration: ' + '[' * 100000 + '}')" >deep.yaml
expect_exit "a sweep nested 100 000 deep is exit 2 at once" 2 $T 5 "$LEV" sweep deep.yaml --out X
$PY -c "print('scene: s.yaml\nset: {' + ', '.join('k%d: 1' % i for i in range(100000)) + '}')" >wide.yaml
expect_exit "a sweep set: of 100 000 keys is exit 2 at once" 2 $T 5 "$LEV" sweep wide.yaml --out X
mkdir -p C && $T 120 "$LEV" sweep r.yaml --out C -q 2>/dev/null
$PY -c "
import json; p='C/cases/0/summary.json'; s=json.load(open(p)); s['junk']={'k%d' % i: i for i in range(100000)}
json.dump(s, open(p, 'w'))"
expect_exit "--collect refuses a summary of 100 000 leaves at once" 1 $T 5 "$LEV" sweep r.yaml --out C --collect
rm C/cases/0/summary.json; echo "[1, 2, 3]" >C/cases/1/summary.json
$T 120 "$LEV" sweep r.yaml --out C -q 2>/dev/null   # (case 1 is run again: not whole)
echo '42' >C/cases/1/summary.json
expect_exit "--collect refuses a summary that is not an object" 1 $T 10 "$LEV" sweep r.yaml --out C --collect
grep -q "not a JSON object" "$TMP/err" && pass "... and says so" || fail "... and says so" "$(cat "$TMP/err")"
mkdir -p M/cases && cp -r FRESH/cases/0 M/cases/0 && $PY -c "
import json; json.dump({'cases': 99999999, 'grid': [], 'seeds': False, 'samples': []}, open('M/sweep.json', 'w'))"
expect_exit "report of a forged \"cases\": 99999999 ends at once" 0 $T 10 "$LEV" report M
[ "$(wc -c <M/report.html)" -lt 5000000 ] && pass "... with a small page" || fail "... with a small page" "$(wc -c <M/report.html)"

# ---- golden images checked at load -----------------------------------------
head -c 100 "$REPO/tests/golden/mid_tube.png" >trunc.png
echo hello >notpng.png
mkfifo fifo.png
mkdir -p folder.png
for g in trunc.png notpng.png fifo.png /dev/zero folder.png; do
    sed "s|a<!--<script>.png|$g|" html.yaml >gold.yaml
    rm -f gold.csv
    expect_exit "golden $g is exit 2" 2 $T 30 "$LEV" run gold.yaml --csv gold.csv
    [ ! -e gold.csv ] && pass "golden $g: nothing written" || fail "golden $g: nothing written"
done

# ---- smaller ones ---------------------------------------------------------
printf 'scene: s.yaml\noutputs: [snapshot]\nsnapshot: 5\n' >snap.yaml
expect_exit "a snapshot past the run is exit 2 at load" 2 $T 30 "$LEV" sweep snap.yaml --out SNAP
grep -q "snap.yaml:3: snapshot: 5 s is past the end of the run" "$TMP/err" && pass "... at its line" || fail "... at its line" "$(cat "$TMP/err")"
sed 's/y.max < 1/y.max over [0, 5] < 1/' html.yaml | grep -v snapshot >win.yaml
expect_exit "a window past the run is exit 2" 2 $T 30 "$LEV" run win.yaml
mkdir -p JD
expect_exit "test --junit DIR/ is exit 2 before any case" 2 $T 30 "$LEV" test s.yaml --junit JD/
grep -q "case" "$TMP/out" && fail "... no case ran" || pass "... no case ran"
expect_exit "test --junit in a missing folder is exit 2" 2 $T 30 "$LEV" test s.yaml --junit nodir/x.xml
printf 'scene: s.yaml\nset: !!map {duration: 0.2}\n' >tag.yaml
expect_exit "a YAML tag in a sweep is exit 2" 2 $T 30 "$LEV" sweep tag.yaml --out TAG
nl=$(printf 'o\nut')
expect_exit "--list with a newline in DIR is exit 2" 2 $T 30 "$LEV" sweep r.yaml --out "$nl" --list

# ---- failing expectations exit 3, named by case and origin -------------------------
cat >fx.yaml <<'YAML'
scene: s.yaml
set: {expect: ["y.max > 0.1"]}
grid:
  input.volts: [3.0, 9.0]
YAML
expect_exit "a sweep whose case fails its expectations exits 3" 3 $T 120 "$LEV" sweep fx.yaml --out FX -q
grep -q "case 0: fx.yaml:2: set.expect: expectation failed: y.max > 0.1" "$TMP/err" &&
    pass "... the message names the case and the sweep file's line" ||
    fail "... the message names the case and the sweep file's line" "$(cat "$TMP/err")"
expect_exit "... and again when the failed cases are finished before (resume)" 3 $T 120 "$LEV" sweep fx.yaml --out FX
grep -q "1 case finished before failed its expectations" "$TMP/err" && pass "... saying so" || fail "... saying so" "$(cat "$TMP/err")"
# concurrent shards share DIR: a temporary at DIR's top is not another run's to remove
: >FX/summary.csv.tmp-XyZ789
$T 120 "$LEV" sweep fx.yaml --out FX --shard 0/2 -q 2>/dev/null
[ -e FX/summary.csv.tmp-XyZ789 ] && pass "a shard leaves DIR's top-level temporaries alone" || fail "a shard leaves DIR's top-level temporaries alone"
