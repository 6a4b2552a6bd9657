#!/bin/sh
# Scene golden images (issue 3): render scenes through the CLI at 320x240 at
# fixed times into OUTDIR as scene_NAME.png.  `make golden` writes them into
# tests/golden; tests/cli/test_render.sh renders them again into a scratch
# folder and compares decoded pixels (levitator imgdiff --min-psnr 40).
# Usage: tests/golden/scenes.sh LEVITATOR OUTDIR [RUN OPTION...]  (e.g. --gl egl)
set -eu
lev=$1; out=$2; shift 2
small="--set render.width=320 --set render.height=240"
# name scene time (s) [more --set]: rising in the pulse; pinned at the cap at
# 9 V; pushed against the wall by the random disturbance of wall_contact;
# FloatShield (motor.model lag) in flight after its pulse: the HUD in % and m/s
while read -r name scene t extra; do
    [ -n "$name" ] || continue
    # shellcheck disable=SC2086
    "$lev" run "scenes/$scene.yaml" --quiet --set duration="$t" $small $extra \
        --snapshot "$t=$out/scene_$name.png" "$@"
done <<LIST
default_rising default 1.5
default_grille default 0.3
top_cap top_cap 3.0
wall_contact wall_contact 2.0 --set render.camera=track
floatshield_pulse floatshield_pulse 1.8
LIST
