#!/bin/sh
# No function in src/ longer than 120 lines (small modules): counted from the
# function's opening line (the first line of its signature, at column 0) to its
# closing brace (a "}" at column 0), the layout every file in src/ uses.
# Usage: tests/cli/test_function_length.sh [build] [--list]  (--list prints
# every function with its length, longest first).
. "$(dirname "$0")/lib.sh"
MAX=120
root=$(cd "$(dirname "$0")/../.." && pwd)
list=0; for a in "$@"; do [ "$a" = --list ] && list=1; done
files=$(find "$root/src" -name '*.c' | sort)
# awk: a column-0 line starting with a letter or "_" opens a declaration; a "{"
# at column 0 after it opens its body; the next "}" at column 0 closes it.
timeout 60 awk '
    FNR == 1 { start = 0; name = ""; inbody = 0 }
    !inbody && /^[A-Za-z_]/ {
        start = FNR; name = $0
        sub(/\(.*/, "", name); sub(/.*[ *]/, "", name)
    }
    !inbody && /^\{/ && start { inbody = 1; next }
    inbody && /^\}/ {
        n = split(FILENAME, p, "/src/")
        printf "%d %s:%d %s\n", FNR - start + 1, "src/" p[n], start, name
        inbody = 0; start = 0
    }
' $files | sort -rn >"$TMP/len"
[ "$list" -eq 1 ] && cat "$TMP/len"
if [ ! -s "$TMP/len" ]; then
    fail "function_length_scan" "no functions found in $root/src"
else
    pass "function_length_scan"
fi
awk -v max=$MAX '$1 > max' "$TMP/len" >"$TMP/long"
if [ -s "$TMP/long" ]; then
    fail "function_length_max_$MAX" "functions over $MAX lines (length file:line name); split them along their steps (docs/design.md):"
    sed 's/^/      /' "$TMP/long"
else
    pass "function_length_max_$MAX"
fi
