#!/usr/bin/env bash
# Behaviour check for refactorings: runs two onering binaries on every point set in data/ and
# compares their files byte for byte.
#   analyze IN -o A.ply --rings R.ply            (with and without --features all)
#   normals IN -o N.ply --method M               (M = onering, svd, quadratic, cubic)
# Usage: scripts/compare-outputs.sh OLD_ONERING NEW_ONERING [WORKDIR]
# Build OLD from the commit before the change, e.g.
#   git worktree add /tmp/old HEAD~1 && cmake -S /tmp/old -B /tmp/old/build -G Ninja && cmake --build /tmp/old/build
# Exit status 0 when every pair of files is identical, 1 otherwise.
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 OLD_ONERING NEW_ONERING [WORKDIR]" >&2
  exit 2
fi
old=$(realpath "$1")
new=$(realpath "$2")
work=${3:-$(mktemp -d)}
mkdir -p "$work/old" "$work/new"
data="$(cd "$(dirname "$0")/.." && pwd)/data"

run_both() {  # NAME ARGS... ; {out} in ARGS is replaced by the side's folder
  local name=$1
  shift
  for side in old new; do
    local bin=$old
    [[ $side == new ]] && bin=$new
    local args=("${@//\{out\}/$work/$side}")
    "$bin" "${args[@]}" --quiet >"$work/$side/$name.log" 2>&1 || {
      echo "FAIL $name: $side binary exited non-zero (see $work/$side/$name.log)"
      return 1
    }
  done
}

status=0
compared=0
for input in "$data"/*; do
  case "$input" in *.ply | *.xyz | *.xyzn | *.pts | *.pwn | *.txt | *.csv | *.off | *.obj) ;; *) continue ;; esac
  base=$(basename "$input")
  run_both "$base.analyze" analyze "$input" -o "{out}/$base.analysis.ply" --rings "{out}/$base.rings.ply" || status=1
  run_both "$base.features" analyze "$input" --features all -o "{out}/$base.features.ply" \
    --rings "{out}/$base.features-rings.ply" || status=1
  for m in onering svd quadratic cubic; do
    run_both "$base.$m" normals "$input" --method "$m" -o "{out}/$base.normals-$m.ply" || status=1
  done
done
for f in "$work"/old/*.ply; do
  g="$work/new/$(basename "$f")"
  compared=$((compared + 1))
  if cmp -s "$f" "$g"; then
    echo "same   $(basename "$f") ($(stat -c %s "$f") bytes)"
  else
    echo "DIFFER $(basename "$f")"
    status=1
  fi
done
echo "$compared files compared; $([[ $status == 0 ]] && echo "all identical" || echo "DIFFERENCES FOUND")"
exit $status
