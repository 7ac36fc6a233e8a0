#!/usr/bin/env bash
# ADES set-up and entry point. On a fresh Debian 12 machine:
#   ./ades.sh run [SCENARIO] [ades run options]   install, build, run a scenario (default straight_day)
#   ./ades.sh test [ctest options]                 install, build, run the whole test suite
#   ./ades.sh build                                install and build only
#   ./ades.sh check-format                         clang-format check of the tracked C++ files
# Environment: ADES_BUILD_DIR (default build), ADES_JOBS (default nproc),
#              ADES_SKIP_SLOW=1 skips the tests labelled "scenario" (full scenario drives)
#              and "slow" (the default model's retraining).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
build_dir="${ADES_BUILD_DIR:-$here/build}"
jobs="${ADES_JOBS:-$(nproc)}"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"

packages=(
  g++ cmake make pkg-config
  libopencv-dev libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  sumo sumo-tools libosmesa6-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format
  gnuplot-nox
)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "[ades.sh] installing: ${missing[*]}" >&2
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# Build chatter goes to stderr so that stdout carries only the program's results.
build() {
  install_missing >&2
  cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" -j "$jobs" >&2
}

cmd="${1:-}"
[ $# -gt 0 ] && shift
case "$cmd" in
  run)
    build
    scenario="$here/scenarios/straight_day.yaml"
    if [ $# -gt 0 ] && [[ "$1" != -* ]]; then scenario="$1"; shift; fi
    exec "$build_dir/harness/ades" run "$scenario" "$@"
    ;;
  test)
    build
    extra=()
    [ "${ADES_SKIP_SLOW:-0}" = 1 ] && extra=(-LE 'scenario|slow')
    cd "$build_dir"
    exec ctest --output-on-failure -j "$jobs" "${extra[@]}" "$@"
    ;;
  build)
    build
    ;;
  check-format)
    install_missing >&2
    cd "$here"
    # Every tracked C++ file, formatted as .clang-format says; the list of offenders on failure.
    git ls-files -z '*.cpp' '*.hpp' '*.h' | xargs -0 clang-format --dry-run --Werror || {
      echo "[ades.sh] formatting: the files above differ from .clang-format; fix with" \
        "clang-format -i FILE" >&2
      exit 1
    }
    echo "[ades.sh] formatting: ok" >&2
    ;;
  *)
    sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
    [ -z "$cmd" ] || [ "$cmd" = -h ] || [ "$cmd" = --help ] || exit 2
    ;;
esac
