# --help of every command: exit 0, its usage on stdout, nothing on stderr; and
# `levitator --help` lists every option that a command's own --help lists.
. tests/cli/lib.sh
"$LEV" --help >"$TMP/main" 2>/dev/null
for c in run analyze identify plot imgdiff; do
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
