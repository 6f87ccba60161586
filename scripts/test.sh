#!/usr/bin/env bash
# Set-up, build, and every test: the README's second command and what CI runs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PATCHSEG_BUILD_DIR:-$root/build}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
# PoCL compiles each OpenCL program on first use (minutes for CLBlast);
# its cache outside the checkout is reused by every later run.
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/patchseg/pocl}"
mkdir -p "$POCL_CACHE_DIR"
ctest --test-dir "$build" --output-on-failure -j "${PATCHSEG_JOBS:-$(nproc)}" --timeout 900
# The Python module: pip install . into a virtual environment in the build
# folder (the compilation in build/wheel/, kept, and through ccache), then
# its tests against the command line just built.
venv="$build/python-venv"
[ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv "$venv"
CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}" "$venv/bin/pip" install --quiet "$root[test]"
PATCHSEG_EXECUTABLE="$build/tools/patchseg" "$venv/bin/python" -m pytest -q "$root/tests/python"
# The same suite under AddressSanitizer + UndefinedBehaviorSanitizer, then a
# short libFuzzer run of every reader (about a minute in all), from a fixed
# seed so that a test run repeats (scripts/fuzz.sh alone draws new seeds).
"$root/scripts/sanitize.sh"
PATCHSEG_FUZZ_SEED="${PATCHSEG_FUZZ_SEED:-1}" "$root/scripts/fuzz.sh" "${PATCHSEG_FUZZ_SECONDS:-8}"
