#!/bin/sh
# Install the Debian packages the project needs (arguments), if any is missing.
# As root it runs apt-get; otherwise it prints the command to run.
set -u
missing=""
for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
echo "deps: missing Debian packages:$missing"
if [ "$(id -u)" = 0 ]; then
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq --no-install-recommends $missing >/dev/null ||
        { echo "deps: apt-get install failed" >&2; exit 1; }
    echo "deps: installed."
else
    echo "deps: run as root:  apt-get install -y$missing" >&2
    exit 1
fi
