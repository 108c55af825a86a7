#!/usr/bin/env bash
# Builds one libFuzzer target per CAN frame decoder with clang++ (-fsanitize=fuzzer,address,
# undefined) and runs each on its seed corpus (tests/fuzz/corpus/<decoder>/).
#
#   tests/fuzz/run_fuzz.sh [--build-dir DIR] [--seconds S | --runs N] [--jobs J] [decoder...]
#
# Default: 6 s per decoder (5 decoders = 30 s, the CI budget). Exit status non-zero on a crash or
# a violated property; crash inputs and the failing decoder's log are left in the build dir. The
# fuzzer binaries are cached there too (replaced atomically, so two runs at once can share it);
# everything else of a run (the inputs it finds, its logs) lives in its own mktemp -d directory,
# removed at exit. Needs clang and libclang-rt-14-dev.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build/fuzz"
seconds=6
runs=""
decoders=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) decoders+=("$1"); shift ;;
  esac
done
all=(arm_command arm_state_kinematics arm_state_dynamics haptic_command haptic_state)
[[ ${#decoders[@]} -gt 0 ]] || decoders=("${all[@]}")
CXX=${CLANGXX:-$(command -v clang++ || true)}
[[ -n "$CXX" ]] || { echo "run_fuzz.sh: clang++ not found (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
mkdir -p "$build"
build=$(cd "$build" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bimanual_fuzz.XXXXXX")
trap 'rm -rf "$tmp" "$build"/.fuzz_*."$$"' EXIT
kind_of() { for i in "${!all[@]}"; do [[ "${all[$i]}" == "$1" ]] && { echo $((i + 1)); return; }; done; echo 0; }
# The codec includes the HAL's value types, which use Eigen.
eigen=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
status=0
for d in "${decoders[@]}"; do
  k=$(kind_of "$d")
  [[ "$k" != 0 ]] || { echo "run_fuzz.sh: unknown decoder '$d' (one of: ${all[*]})" >&2; exit 2; }
  bin="$build/fuzz_$d"
  if [[ ! -x "$bin" || "$bin" -ot "$root/hal/can/codec/src/protocol.cpp" || "$bin" -ot "$here/fuzz_decoder.cpp" ]]; then
    "$CXX" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
      -DBIMANUAL_FUZZ_KIND="$k" -I"$root/hal/can/codec/include" -I"$root/hal/include" $eigen \
      "$here/fuzz_decoder.cpp" "$root/hal/can/codec/src/protocol.cpp" -o "$build/.fuzz_$d.$$"
    mv -f "$build/.fuzz_$d.$$" "$bin"
  fi
  work="$tmp/corpus_$d"
  mkdir -p "$work"
  limit=(-max_total_time="$seconds")
  [[ -z "$runs" ]] || limit=(-runs="$runs")
  echo "== fuzz $d (${limit[*]})"
  set +e
  (cd "$tmp" && "$bin" "${limit[@]}" -max_len=80 -print_final_stats=1 -artifact_prefix="$build/crash_${d}_" \
     "$work" "$here/corpus/$d" 2>&1) | tee "$tmp/log_$d.txt" | grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)"
  rc=${PIPESTATUS[0]}
  set -e
  if [[ $rc -ne 0 ]]; then
    cp "$tmp/log_$d.txt" "$build/log_$d.txt"
    echo "run_fuzz.sh: $d FAILED (exit $rc), see $build/log_$d.txt" >&2
    status=1
  fi
done
exit $status
