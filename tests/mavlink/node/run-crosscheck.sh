#!/bin/sh
# Runs the node-mavlink cross-check; fails (never skips) when node or node-mavlink is missing,
# so a machine without them cannot pass with one check fewer. Usage: run-crosscheck.sh MAVLINK_VECTORS
here=$(cd "$(dirname "$0")" && pwd)
if ! command -v node >/dev/null 2>&1; then
  echo "mavlink_node_crosscheck: node is not installed: run scripts/install-deps.sh" >&2
  exit 1
fi
if [ ! -d "$here/node_modules/node-mavlink" ]; then
  echo "mavlink_node_crosscheck: $here/node_modules/node-mavlink is missing: run scripts/install-deps.sh" >&2
  exit 1
fi
exec node "$here/crosscheck.js" "$@"
