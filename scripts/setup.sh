#!/usr/bin/env bash
# Installs conetrack's Debian 12 build and run-time dependencies (idempotent),
# then configures and builds. Usage: scripts/setup.sh [--no-build] [--sanitize]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libopencv-dev libboost-dev libhdf5-dev
  libcli11-dev libspdlog-dev libfmt-dev libyaml-cpp-dev nlohmann-json3-dev
  libnanoflann-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-h5py python3-numpy python3-yaml ffmpeg
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get -o DPkg::Lock::Timeout=600 update -qq
  $sudo apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends "${missing[@]}"
fi

build_dir="${CONETRACK_BUILD_DIR:-$here/build}"
sanitize=OFF
do_build=1
for a in "$@"; do
  case "$a" in
    --no-build) do_build=0 ;;
    --sanitize) sanitize=ON; build_dir="${CONETRACK_BUILD_DIR:-$here/build-sanitize}" ;;
    *) echo "setup: unknown option $a" >&2; exit 2 ;;
  esac
done
if ((do_build)); then
  generator=(); [ -f "$build_dir/CMakeCache.txt" ] || generator=(-G Ninja)
  cmake -S "$here" -B "$build_dir" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
        -DCONETRACK_SANITIZE="$sanitize" >/dev/null
  cmake --build "$build_dir" -j "$(nproc)"
fi
