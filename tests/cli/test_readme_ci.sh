#!/bin/sh
# The README's "Snapshot tests in your CI" recipe works typed as written:
# its code block is taken from README.md verbatim and run
# line by line in a scratch copy of the project (scenes/ and build/ linked);
# every line exits 0 and the folders it names hold the images.
. "$(dirname "$0")/lib.sh"
ROOT=$(pwd)
BUILD=$(cd "$(dirname "$LEV")" && pwd)
# the first indented block after the heading, up to the first line that is not indented
awk '/^## Snapshot tests in your CI/ { on = 1; next }
     on && /^    / { print substr($0, 5); got = 1; next }
     on && got { exit }' README.md >"$TMP/recipe.sh"
if [ -s "$TMP/recipe.sh" ] && grep -q 'imgdiff' "$TMP/recipe.sh"; then pass readme_ci_recipe_found
else fail readme_ci_recipe_found "$(cat "$TMP/recipe.sh")"; fi
mkdir -p "$TMP/w/build"
ln -s "$ROOT/scenes" "$TMP/w/scenes"
ln -s "$ROOT/data" "$TMP/w/data"
ln -s "$ROOT/shaders" "$TMP/w/shaders"
for f in "$BUILD"/levitator "$BUILD"/levitator-render.so "$BUILD"/liblevitator.so*; do
    [ -e "$f" ] && ln -s "$f" "$TMP/w/build/$(basename "$f")"
done
n=0; bad=""
while IFS= read -r line; do
    [ -n "$line" ] || continue
    n=$((n + 1))
    (cd "$TMP/w" && timeout 120 sh -c "$line") >"$TMP/line.out" 2>&1 || bad="$bad
    line $n: $line: $(tail -n 3 "$TMP/line.out")"
done <"$TMP/recipe.sh"
if [ -z "$bad" ] && [ "$n" -ge 3 ]; then pass "readme_ci_recipe_runs ($n lines)"; else fail readme_ci_recipe_runs "$bad"; fi
[ -s "$TMP/w/golden/top_cap.png" ] && [ -s "$TMP/w/new/top_cap.png" ] && [ -s "$TMP/w/diffs/top_cap.png" ] &&
    pass readme_ci_recipe_outputs || fail readme_ci_recipe_outputs "$(ls -R "$TMP/w" | head -20)"
