#!/usr/bin/env bash
# Installs the Debian packages poresph needs to build, test and plot.
# Idempotent: asks apt only for what dpkg says is missing. Run as root (or with sudo available).
# --petsc: also PETSc with Open MPI and hypre, for -DPORESPH_WITH_PETSC=ON (docs/SPHDIFF.md).
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libopenvdb-dev libboost-iostreams-dev libtbb-dev libblosc-dev zlib1g-dev
  libcgal-dev libeigen3-dev libgsl-dev libtiff-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  gnuplot-nox
)
for arg in "$@"; do
  case "$arg" in
    --petsc) packages+=(petsc-dev openmpi-bin) ;;
    *) echo "install-deps: unknown option $arg (--petsc is the only one)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
