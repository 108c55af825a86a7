#!/usr/bin/env bash
# The whole test suite, from a fresh clone: install what is missing, build, and pass every test
# (unit, simulation, DDS, HIL inside a user-mode Linux guest, short fuzz runs), then the unit tests
# again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./toolchain/setup.sh
jobs="${BIMANUAL_JOBS:-$(nproc)}"

cmake --preset dev
cmake --build --preset dev -j "$jobs"
ctest --preset dev -j "$jobs"

cmake --preset asan
cmake --build --preset asan -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan -j "$jobs"
echo "test.sh: all tests passed"
