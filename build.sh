#!/usr/bin/env bash
# blanch developer entry point: set up (apt-get what is missing), build, then render or test.
#   ./build.sh render   set up + build + render the default job to renders/out/default.{exr,png}
#   ./build.sh test     set up + build + run every test through ctest
#   ./build.sh setup    only install missing Debian packages
#   ./build.sh build    set up + build
# Idempotent: when everything is installed and built, each step is a no-op.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake ninja-build g++ pkg-config
  libembree-dev libopenimageio-dev libopenexr-dev libosd-dev libtinygltf-dev libtbb-dev
  libeigen3-dev nlohmann-json3-dev libgtest-dev libmujoco-dev libqhull-dev libdeflate-dev
  libcairo2-dev fonts-dejavu-core clang-format)

setup() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "build.sh: installing ${missing[*]}" >&2
    local sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
}

build() {
  setup
  if [ ! -f build/build.ninja ]; then
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
  fi
  cmake --build build --parallel "$(nproc)" "$@"
}

case "${1:-}" in
  setup) setup ;;
  build) build ;;
  render) build --target blanch; mkdir -p renders/out; ./build/blanch render "${@:2}" ;;
  test) build; ctest --test-dir build --output-on-failure --parallel "$(nproc)" "${@:2}" ;;
  *) echo "usage: ./build.sh setup|build|render|test" >&2; exit 2 ;;
esac
