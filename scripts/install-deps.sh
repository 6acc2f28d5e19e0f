#!/usr/bin/env bash
# Installs every build, test and report dependency of staygo from Debian packages.
# Idempotent: safe to run again; it only installs what is missing.
set -euo pipefail
packages=(
  build-essential cmake ninja-build g++ pkg-config
  libeigen3-dev libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libfmt-dev
  libgeographiclib-dev libsqlite3-dev libsqlitecpp-dev zlib1g-dev
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  gnuplot-nox python3 python3-sklearn python3-numpy
  python3-dev pybind11-dev python3-pandas python3-pytest python3-torch
  clang clang-format clang-tidy libclang-rt-14-dev ccache
  nodejs
  parallel slurm-wlm munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# npm comes with NodeSource's nodejs; Debian's nodejs needs its own npm package.
if ! command -v npm >/dev/null 2>&1; then
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends npm
fi
# node-mavlink (npm), the independent MAVLink implementation the codec is cross-checked against.
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -d "$repo_root/tests/mavlink/node/node_modules/node-mavlink" ]; then
  npm ci --prefix "$repo_root/tests/mavlink/node" --no-audit --no-fund
fi
