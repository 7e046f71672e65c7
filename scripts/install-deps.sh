#!/usr/bin/env bash
# Installs every Debian 12 package placewise needs to build, test and benchmark. Run as root
# (or with sudo) on a fresh machine; running it again is harmless. With --sanitizers also clang 14
# and its runtimes, for scripts/sanitize.sh and bench/fuzz.
set -euo pipefail

packages=(
  cmake g++ make pkg-config git python3
  libeigen3-dev libceres-dev libnlopt-cxx-dev libcgal-dev libpcl-dev libopencv-dev libpng-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
  libcurl4-openssl-dev libcpp-httplib-dev libreadline-dev
  liburdfdom-dev liborocos-kdl-dev libfcl-dev libompl-dev
  wordnet-dev wordnet-base
  python3-dev pybind11-dev python3-numpy
)
if [ "${1:-}" = "--sanitizers" ]; then
  packages+=(clang-14 libclang-rt-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
