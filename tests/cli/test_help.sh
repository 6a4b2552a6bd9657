# --help of every command: exit 0, its usage on stdout, nothing on stderr; and
# `levitator --help` lists every option that a command's own --help lists.
. tests/cli/lib.sh
"$LEV" --help >"$TMP/main" 2>/dev/null
for c in run analyze identify plot imgdiff test sweep report keys; do
    for h in --help -h; do
        expect_exit "$c $h" 0 "$LEV" $c $h
        if head -n 1 "$TMP/out" | grep -q "^usage: levitator $c " && [ ! -s "$TMP/err" ]; then
            pass "$c $h prints its usage on stdout only"
        else
            fail "$c $h prints its usage on stdout only" "stdout: $(head -c 300 "$TMP/out")" \
                 "stderr: $(head -c 300 "$TMP/err")"
        fi
    done
    # the command's lines in the general usage: from its "levitator CMD" line to the next command
    awk -v c="levitator $c " 'index($0, c) { on = 1; print; next }
                              on && /levitator [a-z-]/ { on = 0 } on { print }' "$TMP/main" >"$TMP/main_$c"
    "$LEV" $c --help 2>/dev/null | grep '^usage:\|^   ' >"$TMP/own_$c"
    miss=""
    for o in $(grep -o -- '--[a-z-]*\( [A-Za-z0-9=.|-]*\)\?' "$TMP/own_$c" | tr ' ' '_' | sort -u); do
        grep -qF -- "$(printf '%s' "$o" | tr '_' ' ')" "$TMP/main_$c" || miss="$miss $o"
    done
    [ -s "$TMP/main_$c" ] && [ -z "$miss" ] && pass "levitator --help lists every option of $c" ||
        fail "levitator --help lists every option of $c" "missing:$miss"
done
grep -q "128 + signal" "$TMP/main" && pass "--help names the exit status 128 + signal" ||
    fail "--help names the exit status 128 + signal"

# each command's --help explains every option of its synopsis (a line "  --OPT ...")
for c in run analyze identify plot imgdiff test sweep report; do
    "$LEV" $c --help >"$TMP/h_$c" 2>/dev/null
    miss=""
    for o in $(grep '^usage:\|^   ' "$TMP/h_$c" | grep -o -- '--[a-z-]*' | sort -u); do
        grep -q -- "^  $o\b" "$TMP/h_$c" || miss="$miss $o"
    done
    [ -z "$miss" ] && pass "$c --help explains every option" || fail "$c --help explains every option" "unexplained:$miss"
done

# levitator keys: a header, then every key with its unit and default
expect_exit keys_ok 0 "$LEV" keys
head -n 1 "$TMP/out" | grep -q '^KEY  *UNIT  *DEFAULT  *VALUES' && pass keys_header || fail keys_header "$(head -n 1 "$TMP/out")"
bad=""
for kv in "motor.resistance ohm" "motor.inductance H" "input.frequency Hz" "initial.omega rad/s" \
          "sphere.mass kg" "disturbance.force_std N" "output.csv_period s" "input.type -"; do
    set -- $kv
    awk -v k="$1" -v u="$2" '$1 == k && $2 == u { f = 1 } END { exit !f }' "$TMP/out" || bad="$bad $1"
done
[ -z "$bad" ] && pass keys_units || fail keys_units "wrong unit for:$bad"
# the defaults are the model's: dt 1 ms, input.type constant, the paper's 2 g sphere
awk '$1 == "dt" && $3 == "0.001" { a = 1 } $1 == "input.type" && $3 == "constant" { b = 1 }
     $1 == "sphere.mass" && $3 == "0.002" { c = 1 } END { exit !(a && b && c) }' "$TMP/out" &&
    pass keys_defaults || fail keys_defaults
n_keys=$(tail -n +2 "$TMP/out" | wc -l)
[ "$n_keys" -ge 70 ] && pass "keys lists $n_keys keys" || fail keys_count "$n_keys"
expect_exit keys_extra_arg 2 "$LEV" keys extra

# every numeric key has a unit: a number, an integer, a list of
# numbers or pairs never shows "-"; "1" (a pure number) only for the keys
# that are truly dimensionless, listed here and in src/scene/scene_keys.c
"$LEV" keys >"$TMP/keys" 2>/dev/null
DIMLESS=" seed motor.damping sphere.restitution sphere.friction input.observer_speed render.crf "
awk -v dl="$DIMLESS" 'NR > 1 {
        what = substr($0, index($0, $4))
        numeric = what ~ /^(number|integer)/ || what ~ /numbers/ || what ~ /pairs$/
        if (numeric && $2 == "-") print "no unit: " $1
        if ($2 == "1" && index(dl, " " $1 " ") == 0) print "\"1\" but not listed as dimensionless: " $1
        if (numeric && index(dl, " " $1 " ") && $2 != "1") print "dimensionless but unit " $2 ": " $1
    }' "$TMP/keys" >"$TMP/units_bad"
[ ! -s "$TMP/units_bad" ] && pass keys_every_number_has_a_unit || fail keys_every_number_has_a_unit "$(cat "$TMP/units_bad")"
bad=""
for kv in "motor.time_constant s" "motor.gain rad/(V_s)" "fan.flow_coeff m^3/rad" "fan.force_coeff N_s^2/m^2" "motor.damping 1"; do
    set -- $kv
    want=$(printf '%s' "$2" | tr '_' ' ')
    awk -v k="$1" -v u="$want" '$1 == k && index($0, " " u " ") { f = 1 } END { exit !f }' "$TMP/keys" || bad="$bad $1"
done
[ -z "$bad" ] && pass keys_units_of_the_pt2_and_gap_flow_laws || fail keys_units_of_the_pt2_and_gap_flow_laws "wrong unit for:$bad"
# the type text reads as English: no "2 to 2", no "list of 4 or 5 numbers >= "
if grep -E '([0-9]+) to \1 numbers|list of [0-9]' "$TMP/keys" >"$TMP/eng"; then
    fail keys_type_text_english "$(cat "$TMP/eng")"
else
    pass keys_type_text_english
fi

# every command and option of --help is in the README's usage block and the
# man page (SYNOPSIS and OPTIONS), and nothing more (driven by the
# help output, so a new command is checked as soon as --help has it)
"$LEV" --help >"$TMP/help" 2>/dev/null
if python3 tests/cli/helpdocs.py "$TMP/help" README.md docs/levitator.1 >"$TMP/hd"; then
    pass help_readme_man_agree
else
    fail help_readme_man_agree "$(head -n 12 "$TMP/hd")"
fi
# ... and the check can fail: a README without --report in test's line
sed 's/\[--report FILE.html\] //' README.md >"$TMP/README.md"
python3 tests/cli/helpdocs.py "$TMP/help" "$TMP/README.md" docs/levitator.1 >/dev/null &&
    fail help_readme_man_check_can_fail || pass help_readme_man_check_can_fail
