#!/bin/sh
# Installs the Node tools the test suite uses (the Khronos glTF validator; playwright-core for the
# annotator's Chromium tests; three.js, whose build annotate/web/vendor copies) into tools/node_modules.
# Idempotent: does nothing when the installed tree already matches tools/package-lock.json.
set -eu

root=$(cd "$(dirname "$0")/.." && pwd)
tools="$root/tools"

if ! command -v npm >/dev/null 2>&1; then
  echo "install-node-tools: npm not found; install Node.js 18+ to run the glTF validator tests" >&2
  exit 1
fi

# npm ci always wipes node_modules; skip it when npm's own record of the install matches the lock.
marker="$tools/node_modules/.package-lock.json"
if [ -f "$marker" ] && [ -d "$tools/node_modules/gltf-validator" ] &&
   [ -d "$tools/node_modules/playwright-core" ] && [ -d "$tools/node_modules/three" ] &&
   [ "$marker" -nt "$tools/package-lock.json" ]; then
  echo "install-node-tools: tools/node_modules is up to date"
  exit 0
fi

npm ci --prefix "$tools" --no-audit --no-fund
