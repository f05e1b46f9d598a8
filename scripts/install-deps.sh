#!/usr/bin/env bash
# Installs the Debian 12 packages OneRing builds and tests with.
# Idempotent: packages already present are skipped, and nothing is run when all are there.
# Usage: scripts/install-deps.sh [--with-tools]
#   --with-tools  also the optional evaluation tools (python3-matplotlib for plots,
#                 python3-open3d for the interoperability test).
set -euo pipefail

packages=(g++ cmake ninja-build pkg-config
  libopenmesh-dev libeigen3-dev libnanoflann-dev libqhull-dev libspectra-dev
  libgtest-dev libgmock-dev libcli11-dev
  libcgal-dev libgmp-dev libmpfr-dev)
if [[ "${1:-}" == "--with-tools" ]]; then
  packages+=(python3 python3-numpy python3-matplotlib python3-open3d)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
