#!/bin/sh
# The compile-time check in src/mavlink/messages.cpp must refuse a message whose members
# disagree with its kFields: messages.cpp is compiled against a copy of messages.hpp with a
# member's type changed (custom_mode of HEARTBEAT and SET_MODE, uint32_t -> uint16_t), and must
# fail with the check's message; the unchanged header must compile. Usage: fields_check_fails.sh CXX SRC_DIR
set -eu
cxx=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags="-std=c++20 -fsyntax-only -I$work -I$src"
mkdir -p "$work/mavlink"
"$cxx" $flags "$src/mavlink/messages.cpp" || { echo "the unchanged messages.cpp does not compile" >&2; exit 1; }
sed 's/^  uint32_t custom_mode = 0;$/  uint16_t custom_mode = 0;/' "$src/mavlink/messages.hpp" >"$work/mavlink/messages.hpp"
if cmp -s "$src/mavlink/messages.hpp" "$work/mavlink/messages.hpp"; then
  echo "the planted change did not apply (the custom_mode lines moved?)" >&2
  exit 1
fi
if "$cxx" $flags "$src/mavlink/messages.cpp" >"$work/out.txt" 2>&1; then
  echo "a member type that disagrees with kFields compiled" >&2
  exit 1
fi
grep -q "disagree with its kFields" "$work/out.txt" || { cat "$work/out.txt" >&2; exit 1; }
echo "fields check: the planted mismatch is refused"
