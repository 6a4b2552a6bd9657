#!/bin/sh
# No cycle among the layers (folders of src/) and none among the files of a
# folder (docs/design.md, Layers and interfaces), read off the built objects
# with nm by tests/cli/check_layers.py.
. "$(dirname "$0")/lib.sh"
build=${1:-build}
timeout 120 python3 "$(dirname "$0")/check_layers.py" "$build"
