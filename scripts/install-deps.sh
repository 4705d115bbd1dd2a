#!/usr/bin/env bash
# Installs the Debian packages neckval needs, only those missing.
# Idempotent: on a machine that has them all it changes nothing.
set -euo pipefail
PACKAGES=(
  cmake g++ make pkg-config
  libsimbody-dev libeigen3-dev          # multibody engine (Simbody 3.7)
  googletest libgtest-dev libbenchmark-dev
  gnuplot-nox                           # plots in reports
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libnlopt-cxx-dev                      # calibration (local polish)
  libopenmpi-dev openmpi-bin            # distributed sweeps (neckval sweep --mpi under mpirun; optional in CMake)
  python3                               # cases/_tools pulse reconstruction scripts
  chromium                              # the report opened in a real browser (tests/robustness/test_browser_report)
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
