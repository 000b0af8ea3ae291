#!/usr/bin/env bash
# blanch developer entry point: set up (apt-get what is missing), build, then render or test.
#   ./build.sh render   set up + build + render the default job to renders/out/default.{exr,png}
#   ./build.sh test     set up + build + run every test through ctest
#   ./build.sh install  set up + build + install blanch into PREFIX (default /usr/local):
#                       PREFIX/bin/blanch, its data in PREFIX/share/blanch and the Python
#                       module in PREFIX/lib/python3.X/dist-packages/blanch
#   ./build.sh setup    only install missing Debian packages
#   ./build.sh build    set up + build
#   ./build.sh sanitize set up + build an ASan + UBSan tree in build-san/ and run every test there
#   ./build.sh fuzz [S] [NAME...]  set up (with clang-14) + build the libFuzzer targets in
#                       build-fuzz/ and run each (or the NAMEd ones) for S seconds (default 60)
# Idempotent: when everything is installed and built, each step is a no-op.
set -euo pipefail
cd "$(dirname "$0")"

PACKAGES=(cmake ninja-build g++ pkg-config
  libembree-dev libopenimageio-dev libopenexr-dev libosd-dev libtinygltf-dev libtbb-dev
  libeigen3-dev nlohmann-json3-dev libgtest-dev libmujoco-dev libqhull-dev libdeflate-dev
  libcairo2-dev fonts-dejavu-core clang-format
  slurm-wlm munge ffmpeg pybind11-dev python3-dev python3-numpy python3-pytest)
# pybind11-dev, python3-*: the Python module (python/, docs/python.md) and its pytest suite.
# slurm-wlm and munge: the farm test (tests/farm/) starts a one-node Slurm cluster of its own
# (docs/farm.md), with its own munge socket: without systemd (CI's containers) installing them
# starts no daemon; under systemd Debian starts a munged of its own, which the test leaves alone.
# ffmpeg: blanch trace and turntable encode trace.mp4 / turntable.mp4 with it when it is on PATH
# (renders/frame_sequence.cpp); the farm test compares a farm's MP4 with a local run's.
# Only for ./build.sh fuzz: clang with libFuzzer and its sanitizer runtimes.
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev)

# ccache, when installed, for every tree. CCACHE_BASEDIR (unless the caller set one) makes the
# compile commands' paths relative, so clones of the repository in other directories (CI's
# clean clones) share the cache; the -g1 trees map their directory to "." in the debug info
# (-fdebug-prefix-map) for the same reason. Only tests/support/test_paths.cpp, whose flags hold
# the configure-time paths, is compiled once per clone.
LAUNCHER=()
if command -v ccache >/dev/null; then
  LAUNCHER=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$PWD}"
fi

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
    cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release "${LAUNCHER[@]}"
  fi
  cmake --build build --parallel "$(nproc)" "$@"
}

# ASan + UBSan (docs/testing.md): its own tree, -O1 with line tables, any undefined behaviour
# fatal, LeakSanitizer on with tests/sanitizer/lsan.supp (third-party libraries' one-time
# allocations only, each justified there). ccache is used when installed.
sanitize() {
  setup
  if [ ! -f build-san/build.ninja ]; then
    local flags="-O1 -g1 -fsanitize=address,undefined -fno-sanitize-recover=undefined"
    flags+=" -fno-omit-frame-pointer -fdebug-prefix-map=$PWD=."
    cmake -S . -B build-san -G Ninja -DCMAKE_BUILD_TYPE=Sanitize \
      -DCMAKE_CXX_FLAGS_SANITIZE="$flags -DNDEBUG" \
      -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="-fsanitize=address,undefined" "${LAUNCHER[@]}"
  fi
  export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1"
  export LSAN_OPTIONS="suppressions=$PWD/tests/sanitizer/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  cmake --build build-san --parallel "$(nproc)"
  ctest --test-dir build-san --output-on-failure --parallel "$(nproc)" "$@"
}

# libFuzzer (docs/testing.md, "Fuzzing"): the whole tree built by clang-14 with coverage
# instrumentation and ASan + UBSan in build-fuzz/, one binary per tests/fuzz/fuzz_<name>.cpp.
# Each runs for the given seconds from its committed seeds (tests/fuzz/corpus/<name>/) and
# past findings (tests/fuzz/regressions/<name>/); what it learns goes to
# build-fuzz/corpus/<name>/, a finding to build-fuzz/findings/<name>/, its log to
# build-fuzz/logs/<name>.log. Exits 1 if any target found something.
fuzz() {
  local seconds="${1:-60}"
  local only=("${@:2}")
  PACKAGES+=("${FUZZ_PACKAGES[@]}")
  setup
  if [ ! -f build-fuzz/build.ninja ]; then
    local flags="-O1 -g1 -fsanitize=fuzzer-no-link,address,undefined"
    flags+=" -fno-sanitize-recover=undefined -fno-omit-frame-pointer -fdebug-prefix-map=$PWD=."
    cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_CXX_COMPILER=clang++-14 \
      -DCMAKE_CXX_FLAGS_FUZZ="$flags -DNDEBUG" \
      -DCMAKE_EXE_LINKER_FLAGS_FUZZ="-fsanitize=address,undefined" -DBLANCH_FUZZ=ON "${LAUNCHER[@]}"
  fi
  local targets=() t
  for n in "${only[@]}"; do
    [ -f "tests/fuzz/fuzz_$n.cpp" ] || { echo "build.sh: no fuzz target '$n' (tests/fuzz/fuzz_$n.cpp)" >&2; return 2; }
  done
  for f in tests/fuzz/fuzz_*.cpp; do
    t=$(basename "$f" .cpp)
    if ((${#only[@]})) && [[ ! " ${only[*]} " == *" ${t#fuzz_} "* ]]; then continue; fi
    grep -q "^build $t:" build-fuzz/build.ninja && targets+=("$t")
  done
  cmake --build build-fuzz --parallel "$(nproc)" --target "${targets[@]}"
  local found=0 name
  for t in "${targets[@]}"; do
    name=${t#fuzz_}
    mkdir -p "build-fuzz/corpus/$name" "build-fuzz/findings/$name" build-fuzz/logs
    echo "build.sh: fuzzing $name for $seconds s" >&2
    if ! UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" "build-fuzz/$t" \
      "build-fuzz/corpus/$name" "tests/fuzz/corpus/$name" \
      $([ -d "tests/fuzz/regressions/$name" ] && echo "tests/fuzz/regressions/$name") \
      -max_total_time="$seconds" -timeout=10 -print_final_stats=1 \
      -artifact_prefix="build-fuzz/findings/$name/" >"build-fuzz/logs/$name.log" 2>&1; then
      found=1
      echo "build.sh: $name: FINDING, see build-fuzz/logs/$name.log" >&2
    fi
    grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units" "build-fuzz/logs/$name.log" >&2 || true
  done
  return $found
}

case "${1:-}" in
  setup) setup ;;
  build) build ;;
  render) build --target blanch; ./build/blanch render -o renders/out/default.exr "${@:2}" ;;
  sanitize) sanitize "${@:2}" ;;
  fuzz) fuzz "${@:2}" ;;
  test) build; ctest --test-dir build --output-on-failure --parallel "$(nproc)" "${@:2}" ;;
  install)
    build --target blanch
    if grep -q "^build _blanch:" build/build.ninja; then build --target _blanch; fi
    prefix="${PREFIX:-/usr/local}"
    sudo=""
    if [ ! -w "$(dirname "$prefix")" ] && [ ! -w "$prefix" ] && [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    $sudo cmake --install build --prefix "$prefix"
    echo "build.sh: installed $prefix/bin/blanch (data in $prefix/share/blanch)" >&2
    if [ -d "$prefix"/lib/python3.*/dist-packages/blanch ]; then
      echo "build.sh: and the Python module in $(echo "$prefix"/lib/python3.*/dist-packages)" >&2
    fi ;;
  *) echo "usage: ./build.sh setup|build|render|test|install|sanitize|fuzz  (install: PREFIX=/usr/local)" >&2; exit 2 ;;
esac
