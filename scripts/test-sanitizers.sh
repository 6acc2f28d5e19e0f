#!/usr/bin/env bash
# Builds the tests with AddressSanitizer and UndefinedBehaviorSanitizer into ./build-asan (or $1)
# and runs them. The build is clang's with the libFuzzer targets in it (STAYGO_FUZZ), so
# scripts/fuzz-all.sh can fuzz from the same build afterwards: `FUZZ_BUILD=build-asan
# scripts/fuzz-all.sh 20`. -O1 -g1, warnings as errors, a unity build (fewer, larger files:
# each header parsed once per target), ccache when present.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build-asan}
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" -DSTAYGO_FUZZ=ON \
  -DSTAYGO_WERROR=ON -DCMAKE_UNITY_BUILD=ON -DSTAYGO_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build_dir" --output-on-failure -j 2 -LE no_sanitizer
