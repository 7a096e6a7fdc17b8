#!/usr/bin/env bash
# Installs the Debian packages clearance needs that are not installed yet.
set -euo pipefail

packages=(
  build-essential cmake
  libeigen3-dev libfcl-dev libccd-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  liburdfdom-dev libassimp-dev libtinyxml2-dev liborocos-kdl-dev libyaml-cpp-dev liboctomap-dev libbullet-dev
  python3 python3-matplotlib python3-dev python3-numpy python3-pytest pybind11-dev doxygen pkgconf
  clang libfuzzer-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
