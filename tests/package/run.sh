#!/usr/bin/env bash
# Installs the build tree BUILD into a fresh prefix, then configures, builds and runs the separate
# project in this folder against it: find_package(onering COMPONENTS ...) as a user calls it.
# Usage: tests/package/run.sh BUILD_DIR INPUT_POINTS
set -euo pipefail
build=$(realpath "$1")
input=$(realpath "$2")
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$here" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/package_check" "$input"
