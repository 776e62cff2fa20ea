#!/usr/bin/env bash
# The README's two Quick start commands.
#   bash CMake/quickstart.sh run    install what is missing, build, run `lumen run phantom`
#   bash CMake/quickstart.sh test   install what is missing, build, run the whole test suite
#                                   (with CI=true also the sanitizer and fuzz tests)
set -euo pipefail
cd "$(dirname "$0")/.."

mode=${1:-run}
case "$mode" in
  run|test) ;;
  *) echo "usage: bash CMake/quickstart.sh run|test" >&2; exit 2 ;;
esac

bash CMake/install-dependencies.sh
cmake --preset default
cmake --build --preset default

# Rendering tests need an X display; Debian's VTK renders through GLX only.
with_display() {
  if [ -z "${DISPLAY:-}" ] && command -v xvfb-run >/dev/null 2>&1; then
    xvfb-run -a -s "-screen 0 1280x1024x24" "$@"
  else
    "$@"
  fi
}

if [ "$mode" = run ]; then
  with_display ./build/bin/lumen run phantom --out lumen-out
else
  with_display ctest --preset default --parallel 2
  # In CI also the sanitizer build of the `sanitize` tests and the readers' fuzz targets
  # (README, "Sanitizers and fuzzing"); LUMEN_SANITIZE=1 runs them locally too.
  if [ "${CI:-}" = true ] || [ "${LUMEN_SANITIZE:-}" = 1 ]; then
    cmake --preset asan
    cmake --build --preset asan-sanitize
    with_display ctest --preset asan --parallel 2
    cmake --preset fuzz
    cmake --build --preset fuzz
    ctest --preset fuzz --parallel 2
  fi
fi
