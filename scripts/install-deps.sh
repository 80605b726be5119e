#!/usr/bin/env bash
# Install every build and run dependency from Debian 12's packages (run as root, or with sudo).
# Skips apt entirely when all packages are already installed, so repeated runs cost nothing.
set -euo pipefail
PKGS=(build-essential cmake libopenmpi-dev openmpi-bin libhdf5-openmpi-dev hdf5-tools libeigen3-dev
      libgsl-dev catch2 libtomlplusplus-dev libcli11-dev libfmt-dev librandom123-dev libbenchmark-dev
      python3-h5py python3-matplotlib python3-numpy python3-scipy python3-pil
      chromium)  # chromium: tests/ensemble/check_report.py renders the report's index.html headless
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
