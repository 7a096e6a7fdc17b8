#!/usr/bin/env bash
# Installs the Debian packages clearance needs that are not installed yet.
set -euo pipefail

packages=(
  build-essential cmake
  libeigen3-dev libfcl-dev libccd-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  liburdfdom-dev libassimp-dev libtinyxml2-dev liborocos-kdl-dev libyaml-cpp-dev liboctomap-dev libbullet-dev libhwy-dev
  python3 python3-matplotlib python3-dev python3-numpy python3-pytest pybind11-dev doxygen pkgconf
  clang libfuzzer-14-dev
  nodejs chromium
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# npm: Debian's package, unless the installed nodejs brings its own.
if ! command -v npm >/dev/null; then missing+=(npm); fi

if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer's Node packages (three.js, esbuild, playwright-core), exactly as
# web/package-lock.json pins them; again only when the lock file changed, so
# builds need no network afterwards.
web="$(cd "$(dirname "$0")/.." && pwd)/web"
stamp="$web/node_modules/.clearance-lock.sha256"
lock_sum="$(sha256sum "$web/package-lock.json" | cut -d' ' -f1)"
if [ "$(cat "$stamp" 2>/dev/null)" != "$lock_sum" ]; then
  echo "install-deps: npm ci in $web"
  (cd "$web" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
  echo "$lock_sum" >"$stamp"
fi
