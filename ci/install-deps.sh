#!/usr/bin/env bash
# Installs the Debian 12 packages galio needs to build, test and run.
# Idempotent and non-interactive: safe to run again; it installs only what is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev          # linear algebra, everywhere
  libceres-dev           # non-linear least squares (estimator)
  libpcl-dev             # PCD files, kd-trees, VLPGrabber oracle in tests
  libmujoco-dev          # vehicle dynamics and scene description (MJCF)
  libembree-dev          # ray casting for the LiDAR and GPS line of sight
  libegl-dev libegl-mesa0 libgl1-mesa-dri libopengl-dev  # headless rendering (surfaceless EGL)
  libgeographiclib-dev   # WGS84 geodesy (LLA <-> ECEF <-> ENU)
  libyaml-cpp-dev        # configuration and dataset metadata
  libcli11-dev           # command-line parsing
  libgtest-dev           # unit tests
  libpcap-dev            # reading and writing VLP-16 pcap captures
  libpng-dev             # writing the PNG figures
  libcairo2-dev fonts-dejavu-core  # text, axes and anti-aliased lines of the report figures
  time                   # peak memory in the benchmarks (/usr/bin/time -v) and of Slurm sweep tasks
  slurm-wlm munge        # galio sweep --executor slurm, and its test on a single-node cluster
  clang                  # libFuzzer targets of the device parsers (ci/fuzz.sh, run by CI)
  clang-format-14        # the tree's formatting, checked by CI (ci/format.sh --check)
  python3                # ci/long_functions.py, the function-length check CI runs
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
