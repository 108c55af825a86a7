#!/usr/bin/env bash
# Runs libFuzzer targets of the fuzz preset (tests/fuzz/CMakeLists.txt lists them, with their
# seeds and dictionaries, in build/fuzz/fuzzers.txt):
#
#   cmake --preset fuzz && cmake --build --preset fuzz
#   tests/fuzz/run_fuzz.sh [--manifest FILE] [--seconds S | --runs N [--max-time S]] [--jobs J]
#                          [name...]
#
# Default: every target for 4 s (what each target's test runs). A measurement run:
# --runs 10000000 --max-time 1800 --jobs 2 (ten million inputs, or what 30 minutes reach).
# Each target runs on a copy-free corpus: new inputs go to the run's own mktemp -d directory
# (removed at exit), the seeds are read from the repository. A crash, a sanitizer report, a
# timeout (-timeout=10 s per input) or an out-of-memory (-rss_limit_mb=2048) fails the run; the
# input that did it is left as build/fuzz/artifacts/<name>/crash-* (or timeout-*, oom-*) with
# the log next to it, to be added to tests/fuzz/corpus/<name>/ once fixed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
manifest="$root/build/fuzz/fuzzers.txt"
seconds=4
runs=""
max_time=1800
jobs=1
names=()
die() { echo "run_fuzz.sh: $*" >&2; exit 2; }
need() { [[ $# -ge 2 && -n "$2" ]] || die "$1 needs a value"; }
while [[ $# -gt 0 ]]; do
  case "$1" in
    --manifest) need "$@"; manifest="$2"; shift 2 ;;
    --seconds) need "$@"; seconds="$2"; shift 2 ;;
    --runs) need "$@"; runs="$2"; shift 2 ;;
    --max-time) need "$@"; max_time="$2"; shift 2 ;;
    --jobs) need "$@"; jobs="$2"; shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) names+=("$1"); shift ;;
  esac
done
for v in seconds max_time jobs; do
  [[ "${!v}" =~ ^[1-9][0-9]*$ ]] || die "--${v//_/-}: '${!v}' must be a whole number > 0"
done
[[ -z "$runs" || "$runs" =~ ^[1-9][0-9]*$ ]] || die "--runs: '$runs' must be a whole number > 0"
[[ -f "$manifest" ]] || die "$manifest not found: cmake --preset fuzz && cmake --build --preset fuzz"
build=$(cd "$(dirname "$manifest")" && pwd)
all=()
while IFS='|' read -r name _; do [[ -n "$name" ]] && all+=("$name"); done <"$manifest"
[[ ${#names[@]} -gt 0 ]] || names=("${all[@]}")
for name in "${names[@]}"; do
  grep -q "^$name|" "$manifest" || die "unknown target '$name' (one of: ${all[*]})"
done
tmp=$(mktemp -d "${TMPDIR:-/tmp}/bimanual_fuzz.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

# run_one NAME: one target; prints one line of figures; status non-zero on any finding.
run_one() {
  local name="$1" line bin dict max_len seeds
  line=$(grep -m1 "^$name|" "$manifest") || die "unknown target '$name' (one of: ${all[*]})"
  IFS='|' read -r _ bin dict max_len seeds <<<"$line"
  [[ -x "$bin" ]] || die "$bin is not built: cmake --build --preset fuzz"
  local work="$tmp/$name" artifacts="$build/artifacts/$name"
  mkdir -p "$work/corpus" "$work/tmp" "$artifacts"
  local args=(-timeout=10 -rss_limit_mb=2048 -max_len="$max_len" -print_final_stats=1
    -artifact_prefix="$artifacts/")
  [[ -z "$dict" ]] || args+=(-dict="$dict")
  if [[ -n "$runs" ]]; then args+=(-runs="$runs" -max_total_time="$max_time")
  else args+=(-max_total_time="$seconds"); fi
  local dirs=("$work/corpus") d
  IFS=',' read -r -a seed_dirs <<<"$seeds"
  for d in "${seed_dirs[@]}"; do [[ -d "$d" ]] && dirs+=("$d"); done
  local start rc
  start=$(date +%s)
  # TMPDIR: what a target writes (fuzz_config's copy of the configuration) stays in the run's own
  # directory.
  set +e
  (cd "$work" && TMPDIR="$work/tmp" "$bin" "${args[@]}" "${dirs[@]}" >"$work/log.txt" 2>&1)
  rc=$?
  set -e
  local execs
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log.txt" | grep -o '[0-9]*$' || true)
  echo "fuzz $name: ${execs:-?} inputs in $(( $(date +%s) - start )) s, exit $rc"
  if [[ $rc -ne 0 ]]; then
    cp "$work/log.txt" "$artifacts/log.txt"
    grep -E "^(==[0-9]+==ERROR|SUMMARY|fuzz property violated|artifact_prefix)" -A3 "$work/log.txt" | head -40 >&2
    echo "run_fuzz.sh: $name FAILED, see $artifacts/log.txt and the input there" >&2
    return 1
  fi
}

# At most `jobs` targets at once, the next one starting as soon as any finishes.
status=0
running=0
for name in "${names[@]}"; do
  if [[ $running -ge $jobs ]]; then
    wait -n || status=1
    running=$((running - 1))
  fi
  run_one "$name" &
  running=$((running + 1))
done
while [[ $running -gt 0 ]]; do
  wait -n || status=1
  running=$((running - 1))
done
exit $status
