#!/usr/bin/env bash
# Large inputs (issue 14): analyze on 5M points, smooth and soup on 2M, repair and reconstruct on
# 1M, each under /usr/bin/time -v. Prints the wall time, the peak memory (maximum resident set
# size) and both per point. The points are sampled uniformly (by area) on a torus -- on a sphere
# for reconstruct, whose spherical embedding refuses any genus but 0 -- written as binary PLY by
# python3 + numpy.
# Usage: scripts/large-inputs.sh [ONERING (default build/apps/onering)] [WORK_DIR (default a temp dir)]
#   ONERING_LARGE="analyze:5000000 smooth:2000000" runs only those (command:points, space-separated).
set -euo pipefail
cd "$(dirname "$0")/.."
onering=$(realpath "${1:-build/apps/onering}")
work=${2:-$(mktemp -d)}
mkdir -p "$work"
cases=${ONERING_LARGE:-"analyze:5000000 smooth:2000000 soup:2000000 repair:1000000 reconstruct:1000000"}

make_surface() {  # make_surface N FILE torus|sphere
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import sys
import numpy as np
n, path, shape = int(sys.argv[1]), sys.argv[2], sys.argv[3]
R, r = 1.0, 0.4
rng = np.random.default_rng(14)
pts = []
have = 0
if shape == "sphere":  # uniform on the unit sphere: normalised Gaussian vectors
    g = rng.normal(size=(n, 3))
    pts.append(g / np.linalg.norm(g, axis=1)[:, None])
    have = n
while have < n:  # rejection sampling: uniform by area on the torus
    m = 2 * (n - have) + 1000
    u = rng.uniform(0, 2 * np.pi, m)
    v = rng.uniform(0, 2 * np.pi, m)
    keep = rng.uniform(0, R + r, m) < R + r * np.cos(v)
    u, v = u[keep], v[keep]
    p = np.stack([(R + r * np.cos(v)) * np.cos(u), (R + r * np.cos(v)) * np.sin(u), r * np.sin(v)], axis=1)
    pts.append(p)
    have += len(p)
p = np.concatenate(pts)[:n].astype('<f8')
with open(path, 'wb') as f:
    f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\n"
             "property double x\nproperty double y\nproperty double z\nend_header\n" % n).encode())
    f.write(p.tobytes())
PY
}

printf '%-12s %-7s %9s %9s %12s %10s %12s %s\n' command shape points seconds "us/point" "peak MiB" "bytes/point" exit
for c in $cases; do
  cmd=${c%%:*}
  n=${c##*:}
  shape=torus
  [[ $cmd == reconstruct ]] && shape=sphere
  input="$work/$shape-$n.ply"
  [[ -f "$input" ]] || make_surface "$n" "$input" "$shape"
  out="$work/$cmd-$n-out.ply"
  log="$work/$cmd-$n.time"
  set +e
  # stderr stays where it is: on a terminal, it shows the progress.
  /usr/bin/time -v -o "$log" "$onering" "$cmd" "$input" -o "$out" >"$work/$cmd-$n.stdout"
  code=$?
  set -e
  secs=$(awk -F': ' '/Elapsed \(wall clock\)/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; ++i) s = s * 60 + t[i]; print s}' "$log")
  kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$log")
  awk -v c="$cmd" -v shape="$shape" -v n="$n" -v s="$secs" -v kb="$kb" -v code="$code" \
    'BEGIN {printf "%-12s %-7s %9d %9.1f %12.2f %10.0f %12.0f %d\n", c, shape, n, s, 1e6 * s / n, kb / 1024, kb * 1024 / n, code}'
  rm -f "$out"
done
echo "(inputs and logs in $work)"
