#!/usr/bin/env bash
# Installs the Debian packages mogra needs, only those that are missing.
#   scripts/install-deps.sh          build and run (make demo)
#   scripts/install-deps.sh --python also what the Python module needs (make python)
#   scripts/install-deps.sh --test   also what the test suite uses (make test), the Python module's
#                                    packages included
set -euo pipefail

build_packages=(
  build-essential cmake pkg-config
  libglm-dev libflann-dev libopenexr-dev libtinygltf-dev libstb-dev libsqlite3-dev
  nlohmann-json3-dev libcli11-dev libgtest-dev
  libdeflate-dev  # ZIP chunks of the take files, 2-3x faster than OpenEXR 3.1's zlib path
  libssl-dev   # SHA-256 of source files and stored data (OpenSSL's libcrypto)
  libcpp-httplib-dev  # the annotator's HTTP server (mogra annotate)
  libassimp-dev  # FBX import (importers/fbx_import.cpp)
  libzip-dev   # the tactics board's download of every player's BVH in one ZIP (board/zip_archive.cpp)
)
test_packages=(
  nodejs        # runs the Khronos glTF validator (npm gltf-validator)
  blender       # imports our .glb and .bvh exports headless: the independent check
  sqlite3       # CLI tests inspect the catalog with it
  python3-numpy # Blender's glTF importer needs it (not pulled in without recommends)
  chromium      # the annotator's end-to-end tests (headless, driven by playwright-core)
  clang libclang-rt-14-dev  # the libFuzzer targets (fuzz/, make fuzz): clang's fuzzer and sanitizer runtimes
  llvm-14       # llvm-symbolizer: fuzz findings with file:line stacks
  clang-format clang-tidy  # make format-check and make tidy (both part of make test)
  python3-matplotlib  # examples/python/synthesize_play.py plots the root paths
)
python_packages=(
  pybind11-dev python3-dev  # the Python module (python/)
  python3-pytest    # its tests (tests/python/)
  python3-venv      # make python: the module in a venv
)

packages=("${build_packages[@]}")
if [[ "${1:-}" == "--test" ]]; then packages+=("${test_packages[@]}" "${python_packages[@]}"); fi
if [[ "${1:-}" == "--python" ]]; then packages+=("${python_packages[@]}"); fi
command -v npm >/dev/null 2>&1 || { [[ "${1:-}" == "--test" ]] && packages+=(npm); }

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if ((${#missing[@]} > 0)); then
  echo "install-deps: installing ${missing[*]}" >&2
  if [[ $(id -u) -ne 0 ]]; then
    if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
      echo "install-deps: need root to install: ${missing[*]}" >&2
      exit 1
    fi
  else
    SUDO=
  fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [[ "${1:-}" == "--test" ]]; then
  "$(dirname "$0")/install-node-tools.sh"
fi
