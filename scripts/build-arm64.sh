#!/usr/bin/env bash
# The arm64 (aarch64) build for companion computers (Raspberry Pi 4/5, Jetson, ...), cross-built
# on an amd64 Debian 12 machine with Debian's aarch64 toolchain and multiarch :arm64 libraries,
# checked under qemu-user, packaged as staygo_<version>_arm64.deb (docs/companion.md):
#
#   scripts/build-arm64.sh [ARM64_BUILD_DIR (build-arm64)] [AMD64_BUILD_DIR (build)]
#
# 1. installs (idempotent) g++-aarch64-linux-gnu, qemu-user-static and the :arm64 -dev packages,
#    after `dpkg --add-architecture arm64`, refusing if apt would remove any installed package;
# 2. configures with cmake/aarch64-linux-gnu.cmake (no Python module, no benchmarks) and builds
#    the command, the library and the test programs of storage, learning, policies and the
#    executor (ccache when present);
# 3. runs those tests under qemu-aarch64 (the executor's against the emulated vehicle);
# 4. compares `staygo simulate --json` (every policy, the three scenarios, both flight profiles),
#    `timings --json`, a learned and an adaptive campaign's CSV and `advise --json` on the store
#    that campaign wrote, under qemu, with the amd64 build's command: byte for byte;
# 5. makes the .deb with cpack and checks its architecture, files and dependencies.
# Prints each step's time. Needs root for step 1 only when something is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-arm64}
amd64_build=${2:-build}
amd64_staygo=$(realpath "$amd64_build/staygo")
[ -x "$amd64_staygo" ] || { echo "build-arm64: no amd64 command at $amd64_build/staygo (build it first: scripts/build.sh)" >&2; exit 1; }
step_start=$SECONDS
step() { echo "== arm64: $1 (previous step $((SECONDS - step_start)) s)"; step_start=$SECONDS; }

step "packages"
# The libraries' :arm64 -dev packages are Multi-Arch: same (installable beside the amd64 ones at
# the same version). libgeographiclib-dev is not: its :arm64 package would replace the amd64 one
# the amd64 build needs, so only the run-time library libgeographiclib23:arm64 is installed and the
# build uses the amd64 package's headers, checked below to be the arm64 package's bytes.
arm64_packages=(libfmt-dev libtomlplusplus-dev libsqlite3-dev libsqlitecpp-dev zlib1g-dev
                libgtest-dev libgmock-dev librapidcheck-dev libgeographiclib23)
host_packages=(g++-aarch64-linux-gnu qemu-user-static dpkg-dev file libgeographiclib-dev)
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  dpkg --add-architecture arm64
  apt-get update -qq
fi
missing=()
for p in "${host_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
for p in "${arm64_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p:arm64" 2>/dev/null | grep -q "install ok installed" || missing+=("$p:arm64")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # apt's choices, before anything is changed: installing the arm64 libraries may upgrade an amd64
  # package to the archive's version (Multi-Arch: same needs equal versions), never remove one.
  plan=$(apt-get -s install --no-install-recommends "${missing[@]}")
  if grep -q '^Remv' <<<"$plan"; then
    echo "build-arm64: apt would remove packages to install ${missing[*]}; refusing:" >&2
    grep '^Remv' <<<"$plan" >&2
    exit 1
  fi
  grep -E '^Inst [^ ]+ \[' <<<"$plan" | sed 's/^/build-arm64: apt upgrades /' || true
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
geographiclib_so=$(ls /usr/lib/aarch64-linux-gnu/libGeographicLib.so.* | grep -E '\.so\.[0-9]+$' | head -1)
headers_check="$build_dir/geographiclib-dev-arm64"
if [ ! -f "$headers_check/checked" ]; then
  rm -rf "$headers_check" && mkdir -p "$headers_check"
  (cd "$headers_check" && apt-get download -qq libgeographiclib-dev:arm64 && dpkg-deb -x ./*.deb root)
  diff -r "$headers_check/root/usr/include/GeographicLib" /usr/include/GeographicLib >/dev/null || {
    echo "build-arm64: GeographicLib's arm64 headers differ from the amd64 package's" >&2; exit 1; }
  touch "$headers_check/checked"
fi

step "configure and build"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DSTAYGO_WERROR=ON -DSTAYGO_PYTHON=OFF \
  -DSTAYGO_BUILD_BENCHMARKS=OFF -DGeographicLib_LIBRARIES="$geographiclib_so" \
  "${launcher[@]}" >/dev/null
tests=(test_storage test_learning test_policies test_executor)
cmake --build "$build_dir" -j "$(nproc)" --target staygo staygo_library "${tests[@]}"
file -b "$build_dir/staygo" | grep -q 'ARM aarch64' || { echo "build-arm64: $build_dir/staygo is not an aarch64 program" >&2; exit 1; }
qemu=(qemu-aarch64-static -L /usr/aarch64-linux-gnu)
arm64_staygo=("${qemu[@]}" "$build_dir/staygo")

step "tests under qemu-aarch64"
status=0
for t in "${tests[@]}"; do
  echo "-- $t"
  "${qemu[@]}" "$build_dir/tests/$t" --gtest_brief=1 || status=1
done
((status == 0)) || { echo "build-arm64: tests failed under qemu" >&2; exit 1; }

step "simulate, timings, campaigns and advice: arm64 under qemu against amd64, byte for byte"
out="$build_dir/compare"
rm -rf "$out" && mkdir -p "$out/amd64" "$out/arm64"
compare_run() {  # NAME ARGS...: runs both, keeps stdout, compares
  local name=$1; shift
  "$amd64_staygo" "$@" >"$out/amd64/$name"
  "${arm64_staygo[@]}" "$@" >"$out/arm64/$name"
}
for policy in wait go random oracle oracle-yesterday learned perceptron adaptive; do
  for scenario in out out-in in-out; do
    compare_run "sim-$policy-$scenario.json" simulate --policy "$policy" --scenario "$scenario" --day 12 --json
  done
  compare_run "sim-auto-$policy.json" simulate --policy "$policy" --profile auto --day 5 --json
done
compare_run timings.json timings --json
compare_run timings-auto.json timings --profile auto --json
for arch in amd64 arm64; do
  if [ $arch = amd64 ]; then cmd=("$amd64_staygo"); else cmd=("${arm64_staygo[@]}"); fi
  "${cmd[@]}" run --policy learned --world changing --scenario in-out --traces 0-1 --days 0-40 \
    --csv "$out/$arch/run-learned.csv" --db "$out/$arch/learned.db" >/dev/null
  "${cmd[@]}" run --policy adaptive --world flip7 --scenario out --traces 0-0 --days 0-30 \
    --csv "$out/$arch/run-adaptive.csv" >/dev/null
  "${cmd[@]}" advise --db "$out/$arch/learned.db" --plan paper --start 08:00 --json |
    sed "s|$out/$arch/||" >"$out/$arch/advise.json"
done
compared=0
for f in "$out/amd64"/*; do
  name=$(basename "$f")
  case $name in *.db) continue ;; esac
  cmp -s "$f" "$out/arm64/$name" || { echo "build-arm64: $name differs between amd64 and arm64 (kept in $out)" >&2; status=1; }
  compared=$((compared + 1))
done
((status == 0)) || exit 1
echo "$compared outputs byte-identical between amd64 and arm64 (qemu)"

step "package"
rm -rf "$build_dir/packages"
cpack --config "$build_dir/CPackConfig.cmake" -G DEB -B "$build_dir/packages" >/dev/null
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build_dir/CMakeCache.txt")
deb="$build_dir/packages/staygo_${version}_arm64.deb"
[ -f "$deb" ] || { echo "build-arm64: cpack made no $deb" >&2; ls "$build_dir/packages" >&2; exit 1; }
dpkg-deb -f "$deb" Architecture | grep -qx arm64
listing=$(dpkg-deb -c "$deb")
for p in ./usr/bin/staygo ./usr/lib/libstaygo.a ./usr/include/staygo/staygo.hpp ./usr/lib/cmake/staygo/staygoConfig.cmake; do
  grep -q " $p\$" <<<"$listing" || { echo "build-arm64: $deb lacks $p" >&2; exit 1; }
done
depends=$(dpkg-deb -f "$deb" Depends)
for d in libc6 libstdc++6 libfmt9 libsqlite3-0 libgeographiclib23 libfmt-dev; do
  grep -qE "(^|, )$d( |,|$)" <<<"$depends" || { echo "build-arm64: $deb does not depend on $d: $depends" >&2; exit 1; }
done
# The packaged command itself (stripped), under qemu: the same bytes as amd64's.
rm -rf "$build_dir/packages/root" && dpkg-deb -x "$deb" "$build_dir/packages/root"
"${qemu[@]}" "$build_dir/packages/root/usr/bin/staygo" simulate --policy learned --day 12 --json |
  cmp -s - "$out/amd64/sim-learned-out.json" || { echo "build-arm64: the packaged command differs" >&2; exit 1; }
echo "$(basename "$deb"): $(stat -c %s "$deb") bytes; Depends: $depends"
step "done"
