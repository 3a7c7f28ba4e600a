#!/usr/bin/env bash
# Installs the Debian packages pqrl needs (idempotent: does nothing when all are present).
set -euo pipefail
packages=(
  build-essential cmake pkg-config clang-format
  clang libclang-rt-14-dev
  libgmp-dev libntl-dev libeigen3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  pari-gp
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib python3-numpy
  python3-dev pybind11-dev python3-pytest python3-setuptools python3-wheel python3-venv python3-pip
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi
echo "setup: installing ${missing[*]}" >&2
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
