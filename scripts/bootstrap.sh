#!/usr/bin/env bash
# Installs what TAIFUN needs (Debian packages, as root) and builds it (Release, -O3).
# Snakemake, Slurm and munge are for the map workflow (workflows/) and its tests, which start a
# private Slurm of their own; the system's Slurm/munge configuration is not used.
# Usage: scripts/bootstrap.sh [build-dir]      (default: build)
#        scripts/bootstrap.sh --no-build        (packages only; the caller configures and builds)
#        scripts/bootstrap.sh --fuzz            (scripts/fuzz.sh: also clang and libFuzzer; no build)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fuzz=0 build_it=1
case "${1:-}" in
  --fuzz) fuzz=1 build_it=0 && shift ;;
  --no-build) build_it=0 && shift ;;
esac
build="${1:-$here/build}"

packages=(build-essential cmake ninja-build pkg-config git libeigen3-dev libhdf5-dev libcli11-dev
          libfmt-dev nlohmann-json3-dev libgtest-dev googletest libbenchmark-dev hdf5-tools python3-numpy python3-h5py
          python3-matplotlib python3-xarray python3-netcdf4 python3-h5netcdf python3-vtk9 netcdf-bin
          snakemake slurmctld slurmd slurm-client munge)
# libFuzzer is in Debian's compiler-rt package of clang 14; only the fuzz build needs it.
((fuzz)) && packages+=(clang libclang-rt-14-dev)
# One dpkg-query for all packages (one per package takes minutes on a loaded machine). It exits
# 1 when a package is unknown to dpkg (never installed: the usual case on a fresh machine), which
# under pipefail would end this script silently before it installs anything.
installed=" $( (dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null || true) |
  awk '/install ok installed$/ {printf "%s ", $1}') "
missing=()
for p in "${packages[@]}"; do
  [[ $installed == *" $p "* ]] || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "bootstrap: missing Debian packages: ${missing[*]} (run as root to install them)" >&2
    exit 1
  fi
  echo "bootstrap: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

((build_it)) || exit 0
. "$here/scripts/generator.sh"
cmake -S "$here" -B "$build" $(cmake_generator "$build") -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)"
