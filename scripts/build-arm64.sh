#!/usr/bin/env bash
# The arm64 (aarch64) build for companion computers (Raspberry Pi 4/5, Jetson, ...), cross-built
# on an amd64 Debian 12 machine with Debian's aarch64 toolchain and multiarch :arm64 libraries,
# checked under qemu-user, packaged as staygo_<version>_arm64.deb (docs/companion.md):
#
#   scripts/build-arm64.sh [ARM64_BUILD_DIR (build-arm64)] [AMD64_BUILD_DIR (build)]
#   scripts/build-arm64.sh --packages        # step 1 alone (CI runs it before the amd64 build)
#
# 1. installs (idempotent) g++-aarch64-linux-gnu, qemu-user-static and the :arm64 packages,
#    after `dpkg --add-architecture arm64`, refusing if apt would remove or downgrade any
#    installed package;
# 2. configures with cmake/aarch64-linux-gnu.cmake (no Python module, no benchmarks) and builds
#    only the command, the library and the test programs of storage, learning, policies and the
#    executor (unity build, ccache when present);
# 3. runs every test of those four programs under qemu-aarch64 (the executor's against the
#    emulated vehicle), each program split in two gtest shards, two at a time;
# 4. compares `staygo simulate --json` (every policy, the three scenarios, both flight profiles),
#    `timings --json`, a learned and an adaptive campaign's CSV and `advise --json` on the store
#    that campaign wrote, under qemu, with the amd64 build's command: byte for byte;
# 5. makes the .deb with cpack and checks its architecture, files and dependencies.
# Prints each step's time. Needs root for step 1 only when something is missing.
set -euo pipefail
cd "$(dirname "$0")/.."
packages_only=
if [ "${1:-}" = --packages ]; then packages_only=1; shift; fi
build_dir=${1:-build-arm64}
amd64_build=${2:-build}
if [ -z "$packages_only" ]; then
  [ -x "$amd64_build/staygo" ] || { echo "build-arm64: no amd64 command at $amd64_build/staygo (build it first: scripts/build.sh)" >&2; exit 1; }
  amd64_staygo=$(realpath "$amd64_build/staygo")
fi
times=()
step_name=
step_start=$SECONDS
step() {  # NAME: ends the previous step (noting its time), starts the next
  [ -z "$step_name" ] || times+=("$(printf '%-44s %4d s' "$step_name" $((SECONDS - step_start)))")
  step_name=$1
  step_start=$SECONDS
  [ -z "$step_name" ] || echo "== arm64: $step_name"
}

step "packages"
# The libraries' :arm64 packages are Multi-Arch: same (installed beside the amd64 ones, at the
# same version: apt may upgrade an amd64 library to the archive's version, which is why CI runs
# this step before its amd64 build). libgeographiclib-dev is not: its :arm64 package would
# replace the amd64 one the amd64 build needs, so only the run-time library libgeographiclib23
# is installed for arm64 and the build uses the amd64 package's headers, checked below to be the
# arm64 package's bytes. libc6:arm64 brings Debian's arm64 loader (/lib/ld-linux-aarch64.so.1),
# the one qemu runs the programs with.
arm64_packages=(libc6 libstdc++6 libfmt-dev libtomlplusplus-dev libsqlite3-dev libsqlitecpp-dev
                zlib1g-dev libgtest-dev libgmock-dev librapidcheck-dev libgeographiclib23)
host_packages=(g++-aarch64-linux-gnu qemu-user-static dpkg-dev file libgeographiclib-dev)
installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  dpkg --add-architecture arm64
  apt-get update -qq
fi
missing=()
for p in "${host_packages[@]}"; do installed "$p" || missing+=("$p"); done
for p in "${arm64_packages[@]}"; do installed "$p:arm64" || missing+=("$p:arm64"); done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # apt's plan, before anything is changed: it may install and upgrade (an amd64 library to the
  # archive's version, for Multi-Arch: same), never remove or downgrade an installed package.
  plan=$(apt-get -s install --no-install-recommends "${missing[@]}")
  if grep -q '^Remv' <<<"$plan"; then
    echo "build-arm64: apt would remove packages to install ${missing[*]}; refusing:" >&2
    grep '^Remv' <<<"$plan" >&2
    exit 1
  fi
  # "Inst NAME [OLD] (NEW ...": a change of an installed package.
  while read -r name old new; do
    if dpkg --compare-versions "$new" lt "$old"; then
      echo "build-arm64: apt would downgrade $name from $old to $new; refusing" >&2
      exit 1
    fi
    echo "build-arm64: apt upgrades $name $old -> $new"
  done < <(sed -n 's/^Inst \([^ ]*\) \[\([^]]*\)\] (\([^ ]*\) .*/\1 \2 \3/p' <<<"$plan")
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
[ -x /lib/ld-linux-aarch64.so.1 ] || { echo "build-arm64: no arm64 loader /lib/ld-linux-aarch64.so.1 (libc6:arm64)" >&2; exit 1; }
# The cross toolchain's C library (libc6-arm64-cross, for linking) may be an older release than
# libc6:arm64: the programs run with the latter, as on an arm64 Debian machine. Never mix the two
# (qemu -L /usr/aarch64-linux-gnu would take the loader from one and libc.so.6 from the other,
# and fork() then loops forever in the child: cmake/aarch64-linux-gnu.cmake).
[ -n "$packages_only" ] && { step ""; printf '  %s\n' "${times[@]}"; exit 0; }
geographiclib_so=$(ls /usr/lib/aarch64-linux-gnu/libGeographicLib.so.* | grep -E '\.so\.[0-9]+$' | head -1)
headers_check="$build_dir/geographiclib-dev-arm64"
if [ ! -f "$headers_check/checked" ]; then
  rm -rf "$headers_check" && mkdir -p "$headers_check"
  (cd "$headers_check" && apt-get download -qq -o APT::Sandbox::User=root libgeographiclib-dev:arm64 && dpkg-deb -x ./*.deb root)
  diff -r "$headers_check/root/usr/include/GeographicLib" /usr/include/GeographicLib >/dev/null || {
    echo "build-arm64: GeographicLib's arm64 headers differ from the amd64 package's" >&2; exit 1; }
  touch "$headers_check/checked"
fi

step "configure and build (command, library, 4 test programs)"
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# CMAKE_SKIP_INSTALL_ALL_DEPENDENCY: cpack installs what was built here instead of building every
# target of the tree first (the other modules' test programs are not needed for the package).
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DSTAYGO_WERROR=ON -DSTAYGO_PYTHON=OFF \
  -DSTAYGO_BUILD_BENCHMARKS=OFF -DCMAKE_SKIP_INSTALL_ALL_DEPENDENCY=ON \
  -DGeographicLib_LIBRARIES="$geographiclib_so" "${launcher[@]}" >/dev/null
tests=(test_executor test_storage test_learning test_policies)  # the longest first
cmake --build "$build_dir" -j "$(nproc)" --target staygo staygo_library "${tests[@]}"
file -b "$build_dir/staygo" | grep -q 'ARM aarch64' || { echo "build-arm64: $build_dir/staygo is not an aarch64 program" >&2; exit 1; }
qemu=(qemu-aarch64-static)  # Debian's arm64 loader and libraries (libc6:arm64, ...): no -L
arm64_staygo=("${qemu[@]}" "$build_dir/staygo")

step "tests under qemu-aarch64 (2 shards per program, 2 at a time)"
# Every test of the four programs: each program's gtest shards (GTEST_TOTAL_SHARDS) together run
# all of its tests once, checked against its --gtest_list_tests. Two shards run at a time (the
# tests already run in parallel under ctest: own temporary folders, ephemeral ports).
logs="$build_dir/test-logs"
rm -rf "$logs" && mkdir -p "$logs"
run_shard() {  # PROGRAM SHARD: one shard's log and exit status in $logs
  local start=$SECONDS status=0
  GTEST_TOTAL_SHARDS=2 GTEST_SHARD_INDEX=$2 qemu-aarch64-static "$build_dir/tests/$1" \
    --gtest_brief=1 >"$logs/$1.$2.log" 2>&1 || status=$?
  echo "$status $((SECONDS - start))" >"$logs/$1.$2.status"
}
export -f run_shard
export build_dir logs
for t in "${tests[@]}"; do printf '%s 0\n%s 1\n' "$t" "$t"; done |
  xargs -P 2 -L 1 bash -c 'run_shard "$0" "$1"'
status=0
for t in "${tests[@]}"; do
  listed=$("${qemu[@]}" "$build_dir/tests/$t" --gtest_list_tests | grep -c '^  ')
  passed=0
  for shard in 0 1; do
    read -r rc seconds <"$logs/$t.$shard.status"
    n=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) tests\?\.$/\1/p' "$logs/$t.$shard.log")
    echo "-- $t shard $shard/2: exit $rc, ${n:-0} passed, $seconds s"
    if [ "$rc" != 0 ]; then cat "$logs/$t.$shard.log"; status=1; fi
    passed=$((passed + ${n:-0}))
  done
  if [ "$passed" != "$listed" ]; then
    echo "build-arm64: $t: $passed tests passed of the $listed it lists" >&2
    status=1
  fi
done
((status == 0)) || { echo "build-arm64: tests failed under qemu (logs in $logs)" >&2; exit 1; }

step "simulate, timings, campaigns and advice: arm64 under qemu against amd64, byte for byte"
out="$build_dir/compare"
rm -rf "$out" && mkdir -p "$out/amd64" "$out/arm64"
campaigns() {  # COMMAND...: a learned campaign with a store, advice from that store, an adaptive one
  local dir=$1; shift
  "$@" run --policy learned --world changing --scenario in-out --traces 1-1 --days 0-40 \
    --csv "$dir/run-learned.csv" --db "$dir/learned.db" >/dev/null
  "$@" advise --db "$dir/learned.db" --plan paper --start 15:48 --json |
    sed "s|$dir/||" >"$dir/advise.json"
  "$@" run --policy adaptive --world flip7 --scenario out --traces 0-0 --days 0-30 \
    --csv "$dir/run-adaptive.csv" >/dev/null
}
campaigns "$out/amd64" "$amd64_staygo"
# The campaign's missions start at 15:47: advice at 15:48 rests on what the store learned.
grep -q '"p": [0-9]' "$out/amd64/advise.json" || { echo "build-arm64: the advice holds no estimate" >&2; exit 1; }
campaigns "$out/arm64" "${arm64_staygo[@]}" &  # the second core's share, beside the loop below
campaigns_pid=$!
compare_run() {  # NAME ARGS...: runs both, keeps stdout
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
wait "$campaigns_pid" || { echo "build-arm64: the arm64 campaigns failed" >&2; exit 1; }
compared=0
for f in "$out/amd64"/*; do
  name=$(basename "$f")
  case $name in *.db | *.db-*) continue ;; esac  # the stores (SQLite files, WAL)
  [ -s "$f" ] || { echo "build-arm64: $name is empty" >&2; status=1; }
  cmp -s "$f" "$out/arm64/$name" || { echo "build-arm64: $name differs between amd64 and arm64 (kept in $out)" >&2; status=1; }
  compared=$((compared + 1))
done
((status == 0)) || exit 1
echo "$compared outputs byte-identical between amd64 and arm64 (qemu)"

step "package (cpack DEB) and its checks"
rm -rf "$build_dir/packages"
cpack --config "$build_dir/CPackConfig.cmake" -G DEB -B "$build_dir/packages" >/dev/null
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build_dir/CMakeCache.txt")
deb="$build_dir/packages/staygo_${version}_arm64.deb"
[ -f "$deb" ] || { echo "build-arm64: cpack made no $deb" >&2; ls "$build_dir/packages" >&2; exit 1; }
arch=$(dpkg-deb -f "$deb" Architecture)
[ "$arch" = arm64 ] || { echo "build-arm64: $deb has Architecture: $arch" >&2; exit 1; }
listing=$(dpkg-deb -c "$deb")
for p in ./usr/bin/staygo ./usr/lib/libstaygo.a ./usr/include/staygo/staygo.hpp \
         ./usr/lib/cmake/staygo/staygoConfig.cmake ./usr/lib/cmake/staygo/staygoTargets.cmake; do
  grep -q " $p\$" <<<"$listing" || { echo "build-arm64: $deb lacks $p" >&2; exit 1; }
done
rm -rf "$build_dir/packages/root" && dpkg-deb -x "$deb" "$build_dir/packages/root"
root="$build_dir/packages/root"
file -b "$root/usr/bin/staygo" | grep -q 'ARM aarch64' ||
  { echo "build-arm64: the packaged command is not an aarch64 program" >&2; exit 1; }
aarch64-linux-gnu-objdump -f "$root/usr/lib/libstaygo.a" | grep -q 'elf64-littleaarch64' ||
  { echo "build-arm64: the packaged library is not aarch64 code" >&2; exit 1; }
# Depends: the command's run-time libraries (dpkg-shlibdeps on the arm64 binary) and the -dev
# packages of the library's CMake package; each one a package of Debian's arm64 archive.
depends=$(dpkg-deb -f "$deb" Depends)
names=" $(sed 's/([^)]*)//g; s/|/,/g; s/,/ /g' <<<"$depends" | tr -s ' ') "
for d in libc6 libstdc++6 libfmt9 libsqlite3-0 libgeographiclib23 libfmt-dev libgeographiclib-dev; do
  [[ $names == *" $d "* ]] || { echo "build-arm64: $deb does not depend on $d: $depends" >&2; exit 1; }
done
for d in $names; do
  apt-cache show "$d:arm64" >/dev/null 2>&1 || { echo "build-arm64: $deb depends on $d, which Debian's arm64 archive lacks" >&2; exit 1; }
done
# The packaged command itself (stripped), under qemu: the same bytes as amd64's.
"${qemu[@]}" "$root/usr/bin/staygo" simulate --policy learned --day 12 --json |
  cmp -s - "$out/amd64/sim-learned-out.json" || { echo "build-arm64: the packaged command differs" >&2; exit 1; }
echo "$(basename "$deb"): $(stat -c %s "$deb") bytes; Depends: $depends"
step ""
echo "== arm64: step times"
printf '  %s\n' "${times[@]}"
echo "  total                                        $SECONDS s"
