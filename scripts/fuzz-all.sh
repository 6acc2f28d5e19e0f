#!/usr/bin/env bash
# Builds every libFuzzer target of fuzz/ (clang, ASan + UBSan, the staygo libraries
# instrumented) and runs each for a bounded time. Usage: scripts/fuzz-all.sh [SECONDS_EACH]
# (default 20; FUZZ_SECONDS works too) [TARGET...] (default: all). Exits non-zero on the first
# crash, leak or timeout; the reproducer is left in build-fuzz/artifacts/. Each target's corpus
# grows in build-fuzz/corpus/TARGET across runs; seeds come from examples/, config/ and
# fuzz/seeds/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-${FUZZ_SECONDS:-20}}"
shift || true
out="$root/build-fuzz"
all=(plan_csv_fuzz plan_qgc_fuzz plan_wpl_fuzz world_toml_fuzz setup_toml_fuzz param_file_fuzz
     calibration_fuzz experience_csv_fuzz mission_log_fuzz mavlink_parser_fuzz)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

cmake -S "$root" -B "$out" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DSTAYGO_FUZZ=ON -DSTAYGO_BUILD_TESTS=OFF \
  -DSTAYGO_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$out" -j "${FUZZ_JOBS:-2}" --target "${targets[@]}"

# Seed directories per target: the project's own files of that kind (libFuzzer reads them
# recursively and only reads them: new inputs go to the corpus).
seeds_for() {
  case "$1" in
    plan_*) echo "$root/examples/plans" ;;
    world_toml_fuzz) echo "$root/config/worlds" ;;
    setup_toml_fuzz) echo "$root/config" ;;
    param_file_fuzz) echo "$root/config/params" ;;
    calibration_fuzz) echo "$root/config/calibration" ;;
    experience_csv_fuzz) echo "$root/fuzz/text-seeds/experience" ;;
    mission_log_fuzz) echo "$root/fuzz/text-seeds/mission_log" ;;
    mavlink_parser_fuzz) echo "$root/fuzz/seeds" ;;
  esac
}

mkdir -p "$out/artifacts"
for target in "${targets[@]}"; do
  corpus="$out/corpus/$target"
  mkdir -p "$corpus"
  echo "== $target: ${seconds}s"
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: one allocating 2 GB is a bug.
  set +e
  (cd "$out/artifacts" && "$out/fuzz/$target" -max_total_time="$seconds" -timeout=10 \
     -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$target-" \
     "$corpus" $(seeds_for "$target")) >"$out/$target.log" 2>&1
  status=$?
  set -e
  tail -n 12 "$out/$target.log"
  if [ "$status" -ne 0 ]; then
    echo "fuzz-all: $target failed (status $status); log $out/$target.log, reproducer in" \
      "$out/artifacts/" >&2
    exit 1
  fi
done
echo "fuzz-all: ${#targets[@]} targets, ${seconds}s each, no crash"
