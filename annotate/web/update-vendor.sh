#!/bin/sh
# Refreshes vendor/ from the three.js pinned in tools/package-lock.json (npm ci --prefix tools
# first). The vendored copies are committed so that building mogra needs no network or npm.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
three="$here/../../tools/node_modules/three"
cp "$three/build/three.module.min.js" "$here/vendor/three.module.min.js"
cp "$three/examples/jsm/controls/OrbitControls.js" "$here/vendor/OrbitControls.js"
# The tactics board loads scene.glb with three's own loader (relative import kept: loaders/, utils/).
mkdir -p "$here/vendor/loaders" "$here/vendor/utils"
cp "$three/examples/jsm/loaders/GLTFLoader.js" "$here/vendor/loaders/GLTFLoader.js"
cp "$three/examples/jsm/utils/BufferGeometryUtils.js" "$here/vendor/utils/BufferGeometryUtils.js"
echo "vendor/: three $(node -p "require('$three/package.json').version")"
