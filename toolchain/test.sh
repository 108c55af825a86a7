#!/usr/bin/env bash
# The whole test suite, from a fresh clone: install what is missing, build, and pass every test
# (unit, simulation, DDS, HIL inside a user-mode Linux guest), then the unit tests again under
# AddressSanitizer + UndefinedBehaviorSanitizer, a short libFuzzer run of every input door (clang),
# and the aarch64 cross build of the loop core.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./toolchain/setup.sh
jobs="${BIMANUAL_JOBS:-$(nproc)}"

cmake --preset dev
cmake --build --preset dev -j "$jobs"
ctest --preset dev -j "$jobs"

# The sanitizer stage runs the unit label: it builds those tests and the programs they start only.
cmake --preset asan
cmake --build --preset asan -j "$jobs" --target bimanual_unit_tests
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --preset asan -j "$jobs"
# Every door that takes outside input, fuzzed for a few seconds each (tests/fuzz, docs/fuzzing.md).
cmake --preset fuzz
cmake --build --preset fuzz -j "$jobs"
ctest --preset fuzz -j "$jobs"
# The cross build of the loop core (hal, control, firmware/loop and rt) for the aarch64 control
# computer: it must keep building with nothing but Eigen.
cmake --preset aarch64
cmake --build --preset aarch64 -j "$jobs"
echo "test.sh: all tests passed"
