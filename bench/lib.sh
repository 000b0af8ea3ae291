# Shared by the bench/compare_*.sh scripts (source it): the options and checks both need before
# timing.

# compare_setup NAME HELP_LINES FLAG VAR JOB OUT BUILD_DIR ARGS...: what both comparisons do
# before timing. Starts from JOB, 64 spp at 512x512 on 2 threads, 2 runs each and OUT; reads
# ARGS (parse_compare_args); checks Blender; finds blanch (find_blanch, BUILD_DIR); makes OUT.
compare_setup() {
  local name="$1" help_lines="$2" flag="$3" var="$4" build_dir="$7"
  JOB="$5" SPP=64 RES=512x512 THREADS=2 RUNS=2 BLANCH="" OUT="$6"
  shift 7
  parse_compare_args "$name" "$help_lines" "$flag" "$var" "$@"
  require_blender "$name"
  find_blanch "$name" "$build_dir"
  mkdir -p "$OUT"
}

now() { date +%s.%N; }

# parse_compare_args NAME HELP_LINES FLAG VAR ARGS...: reads the shared options into JOB SPP RES
# THREADS RUNS BLANCH OUT, and sets VAR to 1, or to 0 when the script's own switch FLAG is given;
# -h prints the calling script's header lines HELP_LINES (a sed range).
parse_compare_args() {
  local name="$1" help_lines="$2" flag="$3" var="$4"
  shift 4
  printf -v "$var" 1
  while [ $# -gt 0 ]; do
    case "$1" in
      --job) JOB="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"; shift 2 ;;
      --spp) SPP="$2"; shift 2 ;;
      --res) RES="$2"; shift 2 ;;
      --threads) THREADS="$2"; shift 2 ;;
      --runs) RUNS="$2"; shift 2 ;;
      --blanch) BLANCH="$2"; shift 2 ;;
      --out) OUT="$2"; shift 2 ;;
      -h|--help) sed -n "${help_lines}p" "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
      "$flag") printf -v "$var" 0; shift ;;
      *) echo "$name: unknown argument $1" >&2; exit 2 ;;
    esac
  done
}

# require_blender NAME: exit 1 with the install hint if Blender is missing.
require_blender() {
  command -v blender >/dev/null || {
    echo "$1: blender not found (apt-get install -y --no-install-recommends blender python3-numpy)" >&2
    exit 1
  }
}

# find_blanch NAME BUILD_DIR: sets BLANCH to build/blanch (or builds BUILD_DIR/blanch when it is
# missing) unless BLANCH is already set, and warns when sources are newer than the binary.
find_blanch() {
  local name="$1" dir="$ROOT/$2"
  if [ -z "$BLANCH" ]; then
    BLANCH="$ROOT/build/blanch"
    if [ ! -x "$BLANCH" ]; then
      echo "$name: build/blanch missing; building $2/blanch" >&2
      [ -f "$dir/build.ninja" ] || cmake -S "$ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
      cmake --build "$dir" --target blanch -j2
      BLANCH="$dir/blanch"
    fi
  fi
  local newer
  newer="$(cd "$ROOT" && find core geometry report domain bsdf renders scenes cli fitting -name '*.cpp' -newer "$BLANCH" 2>/dev/null | head -3 | tr '\n' ' ')"
  [ -z "$newer" ] || echo "$name: note: sources newer than $BLANCH: $newer" >&2
}
