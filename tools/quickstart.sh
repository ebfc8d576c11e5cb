#!/usr/bin/env bash
# The main job on built-in defaults: install what is missing, build, make a medium, solve it, print tau.
#   tools/quickstart.sh [output-dir]        (default: ./quickstart)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-quickstart}
"$root/tools/install-deps.sh"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" -j2 --target mkmedium sphdiff
mkdir -p "$out"
"$root/build/tools/mkmedium/mkmedium" --plates --angle 45 -o "$out/medium.vdb"
"$root/build/tools/sphdiff/sphdiff" "$out/medium.vdb" --report "$out/report.json"
