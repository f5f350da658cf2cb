#!/usr/bin/env bash
# Installs the Debian packages pgaccs builds with, if any is missing. Needs root (or sudo).
set -euo pipefail
packages=(
  g++ cmake ninja-build pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libfmt-dev libtomlplusplus-dev nlohmann-json3-dev libcli11-dev
  libpagmo-dev libtbb-dev libboost-serialization-dev libeigen3-dev
  libssl-dev libxsimd-dev
  pybind11-dev python3-dev python3-numpy python3-matplotlib python3-pytest python3-pandas python3-distributed
  python3-venv python3-pip python3-setuptools python3-wheel
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "pgaccs: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
