#!/usr/bin/env bash
# Runs clang-tidy (checks in .clang-tidy) over the library and CLI sources, using the compile
# database of ./build (or $1). Fails on any diagnostic, on any clang-tidy run that fails, and when
# clang-tidy or run-clang-tidy is missing or reports nothing on a file with a known finding.
# CLANG_TIDY names the clang-tidy binary (default: clang-tidy on PATH).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
tidy=${CLANG_TIDY:-clang-tidy}
fail() { echo "check-tidy: $*" >&2; exit 1; }
tidy_path=$(command -v "$tidy") || fail "$tidy not found (scripts/install-deps.sh installs clang-tidy)"
command -v run-clang-tidy >/dev/null || fail "run-clang-tidy not found (package clang-tidy)"
[ -f "$build_dir/compile_commands.json" ] || fail "no $build_dir/compile_commands.json (build first)"

# run-clang-tidy (LLVM 14) always passes --use-color, so diagnostics begin with escape codes:
# strip them before looking for "/path/file.cpp:L:C: warning:" lines.
diagnostics_in() { sed -E 's/\x1b\[[0-9;]*[A-Za-z]//g' | awk '/^\/.*: (warning|error):/'; }

# The same pipeline (run-clang-tidy, its output, the filter) must find a planted finding, or a
# clang-tidy that checks nothing, or a filter that matches nothing, would pass.
canary_dir=$(mktemp -d)
trap 'rm -rf "$canary_dir"' EXIT
printf 'int* canary() { return 0; }\n' >"$canary_dir/canary.cpp"
printf '[{"directory": "%s", "command": "clang++ -std=c++20 -c canary.cpp", "file": "canary.cpp"}]\n' \
  "$canary_dir" >"$canary_dir/compile_commands.json"
canary_status=0
canary_out=$(cd "$canary_dir" && run-clang-tidy -quiet -clang-tidy-binary "$tidy_path" -p . \
  -checks='-*,modernize-use-nullptr' canary.cpp 2>&1) || canary_status=$?
diagnostics_in <<<"$canary_out" | grep -q 'modernize-use-nullptr' ||
  fail "$tidy_path finds nothing in a file with a known finding (status $canary_status): $canary_out"

# The product's translation units in the compile database: each src/ file, or in a unity build
# (-DCMAKE_UNITY_BUILD=ON) the unity files that include them, so that every header and source is
# parsed once per batch instead of once per file (HeaderFilterRegex reports what they include).
files=$(python3 - "$PWD" "$(cd "$build_dir" && pwd)" <<'PY'
import json, os, sys
root, build = sys.argv[1], sys.argv[2]
entries = json.load(open(os.path.join(build, "compile_commands.json")))
for e in entries:
    f = os.path.normpath(os.path.join(e["directory"], e["file"]))
    if f.startswith(os.path.join(root, "src") + os.sep) or f.startswith(os.path.join(build, "src") + os.sep):
        print(f)
PY
)
[ -n "$files" ] || fail "no src/ files in $build_dir/compile_commands.json"
status=0
out=$(run-clang-tidy -quiet -clang-tidy-binary "$tidy_path" -p "$build_dir" -j "$(nproc)" $files 2>&1) ||
  status=$?
# Unity files are generated (#include of each .cpp, which bugprone-suspicious-include reports):
# a diagnostic placed in one of them is about that generated text, not about the sources.
build_abs=$(cd "$build_dir" && pwd)
diagnostics=$(diagnostics_in <<<"$out" | awk -v generated="$build_abs/" 'index($0, generated) != 1')
if [ -n "$diagnostics" ]; then
  printf '%s\n' "$diagnostics"
  fail "$(printf '%s\n' "$diagnostics" | wc -l) diagnostics"
fi
if [ "$status" -ne 0 ]; then
  printf '%s\n' "$out" | tail -n 20 >&2
  fail "run-clang-tidy failed (status $status)"
fi
echo "clang-tidy: $(echo "$files" | wc -w) files clean"
