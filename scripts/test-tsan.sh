#!/usr/bin/env bash
# Builds the tests that use threads with ThreadSanitizer into ./build-tsan (or $1) and runs them:
# the parallel reproduction (test_experiments, and `staygo reproduce --jobs` through the CLI
# tests), the MAVLink executor against its threaded fake vehicle (test_executor), the store's
# crash tests (test_storage), and the output writer's FIFO test (test_core).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-tsan}
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
# -O1 -g1: what the sanitizer runtimes are made for, and a faster build than -O2 -g.
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTAYGO_TSAN=ON -DSTAYGO_WERROR=ON \
  -DCMAKE_UNITY_BUILD=ON -DSTAYGO_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
threaded=(test_experiments test_executor test_storage test_core)
cmake --build "$build_dir" -j "$(nproc)" --target staygo "${threaded[@]}"
export TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1
status=0
for t in "${threaded[@]}"; do
  echo "== $t (ThreadSanitizer)"
  "$build_dir/tests/$t" --gtest_brief=1 || status=1
done
exit "$status"
