# Helpers for the CLI tests: each check prints "PASS: name" or "FAIL: name".
# $LEV is the levitator binary; $TMP a scratch folder removed at exit.
set -u
LEV=${LEV:-build/levitator}
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
pass() { echo "PASS: $1"; }
fail() { echo "FAIL: $1"; shift; [ $# -gt 0 ] && printf '    %s\n' "$@"; }
# expect_exit NAME CODE CMD...   (stderr of CMD in $TMP/err, stdout in $TMP/out)
expect_exit() {
    name=$1; want=$2; shift 2
    "$@" >"$TMP/out" 2>"$TMP/err"; got=$?
    if [ "$got" -eq "$want" ]; then pass "$name"; else fail "$name" "exit $got, want $want: $*" "$(head -c 600 "$TMP/err")"; fi
}
# expect_grep NAME PATTERN FILE
expect_grep() {
    if grep -q -- "$2" "$3"; then pass "$1"; else fail "$1" "no '$2' in $3:" "$(head -c 600 "$3")"; fi
}
