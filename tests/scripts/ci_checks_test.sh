#!/usr/bin/env bash
# The CI checks can fail: scripts/check-tidy.sh fails on a missing clang-tidy, on one that exits
# 127 (a broken install), on one that checks nothing, and on findings; the node-mavlink
# cross-check fails (not skips) without its node modules. Usage: ci_checks_test.sh BUILD_DIR
set -uo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build_dir=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
check() {  # check NAME EXPECTED_TEXT COMMAND...: the command must fail and print EXPECTED_TEXT
  local name=$1 expected=$2
  shift 2
  local out status=0
  out=$("$@" 2>&1) || status=$?
  if [ "$status" -eq 0 ]; then
    echo "FAIL $name: exit status 0; output: $out"
    failures=$((failures + 1))
  elif ! grep -qF -- "$expected" <<<"$out"; then
    echo "FAIL $name: status $status but no '$expected' in: $out"
    failures=$((failures + 1))
  else
    echo "ok   $name (status $status)"
  fi
}

mkdir -p "$work/bin127" "$work/silent" "$work/findings"
printf '#!/bin/sh\nexit 127\n' >"$work/bin127/clang-tidy"
printf '#!/bin/sh\nexit 0\n' >"$work/silent/clang-tidy"
# Reports one finding on every file it is given (and on the canary).
cat >"$work/findings/clang-tidy" <<'STUB'
#!/bin/sh
for a in "$@"; do
  case "$a" in *.cpp) echo "$a:1:1: warning: use nullptr [modernize-use-nullptr]" ;; esac
done
exit 0
STUB
# The same finding as clang-tidy prints it under run-clang-tidy's --use-color (LLVM 14 always
# passes it): each line begins with an escape code, not with the path.
mkdir -p "$work/colour"
cat >"$work/colour/clang-tidy" <<'STUB'
#!/bin/sh
for a in "$@"; do
  case "$a" in
    *.cpp) printf '\033[1m%s:1:14: \033[0m\033[0;1;35mwarning: \033[0m\033[1muse nullptr [modernize-use-nullptr]\033[0m\n' "$a" ;;
  esac
done
exit 0
STUB
chmod +x "$work"/*/clang-tidy

check "check-tidy, clang-tidy missing" "not found" \
  env CLANG_TIDY="$work/no-such-clang-tidy" "$root/scripts/check-tidy.sh" "$build_dir"
check "check-tidy, clang-tidy exits 127" "finds nothing" \
  env PATH="$work/bin127:$PATH" "$root/scripts/check-tidy.sh" "$build_dir"
check "check-tidy, clang-tidy checks nothing" "finds nothing" \
  env PATH="$work/silent:$PATH" "$root/scripts/check-tidy.sh" "$build_dir"
check "check-tidy, findings" "diagnostics" \
  env PATH="$work/findings:$PATH" "$root/scripts/check-tidy.sh" "$build_dir"
check "check-tidy, coloured findings" "diagnostics" \
  env PATH="$work/colour:$PATH" "$root/scripts/check-tidy.sh" "$build_dir"
check "check-tidy, no compile database" "compile_commands.json" \
  "$root/scripts/check-tidy.sh" "$work/empty-build"

# The cross-check's runner, away from its node_modules.
mkdir -p "$work/node"
cp "$root/tests/mavlink/node/run-crosscheck.sh" "$root/tests/mavlink/node/crosscheck.js" "$work/node/"
check "node-mavlink cross-check without node_modules" "node-mavlink is missing" \
  sh "$work/node/run-crosscheck.sh" /bin/true
check "node-mavlink cross-check without node" "node is not installed" \
  env PATH="$work/silent" /bin/sh "$root/tests/mavlink/node/run-crosscheck.sh" /bin/true

# The repository stands alone: nothing names the folder outside it that held its sources.
outside=$(git -C "$root" grep -nE '\.\./shared|/work/shared' -- . ':!tests/scripts/ci_checks_test.sh')
if [ -n "$outside" ]; then
  echo "FAIL files name a folder outside the repository:"
  echo "$outside"
  failures=$((failures + 1))
else
  echo "ok   nothing names ../shared"
fi
# Every 'paper-setup §N' citation points at a section of docs/paper-setup.md.
for n in $(git -C "$root" grep -ohE 'paper-setup §[0-9]+' | sort -u | sed 's/.*§//'); do
  if ! grep -qE "^## $n\. " "$root/docs/paper-setup.md"; then
    echo "FAIL paper-setup §$n is cited but docs/paper-setup.md has no section $n"
    failures=$((failures + 1))
  fi
done
echo "ok   paper-setup citations: $(git -C "$root" grep -ohE 'paper-setup §[0-9]+' | wc -l)"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) passed when they should have failed"
  exit 1
fi
