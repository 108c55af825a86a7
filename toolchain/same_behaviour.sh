#!/usr/bin/env bash
# Shows that a change of structure changed no behaviour: every shipped scenario, with and without
# SEIKO (same seeds), run by two builds of bimanual_fw; their summary JSONs (every field but the
# timing ones) and their CSVs (every column but SEIKO's solve time) must be byte-identical.
#
#   toolchain/same_behaviour.sh [BASE_REF]       build BASE_REF (default: the redesign's base,
#                                                issue 13) in a temporary worktree, build this tree,
#                                                run both, compare
#   toolchain/same_behaviour.sh record FW OUT [SRC]  run every scenario of SRC (default: this tree)
#                                                with the binary FW into OUT/
#   toolchain/same_behaviour.sh compare A B      compare two recorded directories
#
# Timing fields differ from run to run and are left out: cycle_time_us and seiko_time_us in the
# summary, solve_time_us in seiko_status.csv. Exit status 0 when everything else is identical.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
base_ref_default=47c7298  # main before the redesign of the house (issue 13)

record() {
  local fw="$1" out="$2" src="${3:-$root}"
  mkdir -p "$out"
  local pids=()
  for scenario in "$src"/config/scenarios/*.yaml; do
    local name
    name="$(basename "$scenario" .yaml)"
    for variant in seiko no_seiko; do
      local flags=(--backend sim --scenario "$scenario" --fast)
      [[ "$variant" == no_seiko ]] && flags+=(--no-seiko)
      local dir="$out/$name.$variant"
      mkdir -p "$dir/csv"
      "$fw" "${flags[@]}" --summary "$dir/summary.json" --csv "$dir/csv" >"$dir/stdout.txt" 2>&1 &
      pids+=($!)
      if ((${#pids[@]} >= ${BIMANUAL_JOBS:-2})); then
        wait "${pids[0]}"
        pids=("${pids[@]:1}")
      fi
    done
  done
  for p in "${pids[@]}"; do wait "$p"; done
}

# The summary without its timing fields, one canonical text.
strip_summary() {
  /usr/bin/python3 -c '
import json, sys
s = json.load(open(sys.argv[1]))
for k in ("cycle_time_us", "seiko_time_us"):
    s.pop(k, None)
print(json.dumps(s, indent=1, sort_keys=True))' "$1"
}

# A CSV without the named column.
drop_column() {
  /usr/bin/python3 -c '
import sys
rows = open(sys.argv[1]).read().splitlines()
head = rows[0].split(",")
k = head.index(sys.argv[2])
for r in rows:
    f = r.split(",")
    print(",".join(f[:k] + f[k + 1:]))' "$1" "$2"
}

compare() {
  local a="$1" b="$2" bad=0 runs=0 files=0
  for da in "$a"/*/; do
    local run
    run="$(basename "$da")"
    local db="$b/$run"
    runs=$((runs + 1))
    if [[ ! -f "$db/summary.json" ]]; then
      echo "DIFFERENT: $run: no summary in $b"
      bad=1
      continue
    fi
    if ! diff <(strip_summary "$da/summary.json") <(strip_summary "$db/summary.json") >"$b/$run.summary.diff"; then
      echo "DIFFERENT: $run/summary.json (see $b/$run.summary.diff)"
      bad=1
    fi
    for fa in "$da"csv/*.csv; do
      local f
      f="$(basename "$fa")"
      files=$((files + 1))
      if [[ "$f" == seiko_status.csv ]]; then
        cmp -s <(drop_column "$fa" solve_time_us) <(drop_column "$db/csv/$f" solve_time_us) ||
          { echo "DIFFERENT: $run/csv/$f"; bad=1; }
      else
        cmp -s "$fa" "$db/csv/$f" || { echo "DIFFERENT: $run/csv/$f"; bad=1; }
      fi
    done
  done
  if ((bad == 0)); then
    echo "same_behaviour: identical: $runs runs, their summaries and $files CSV files"
  fi
  return "$bad"
}

build_fw() {
  local src="$1" bin="$2"
  cmake -S "$src" -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIMANUAL_BUILD_TESTS=OFF \
    -DBIMANUAL_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build "$bin" --target bimanual_fw -j "${BIMANUAL_JOBS:-2}" >/dev/null
  find "$bin" -name bimanual_fw -type f -perm -u+x | head -1
}

case "${1:-}" in
  record) record "$2" "$3" "${4:-$root}" ;;
  compare) compare "$2" "$3" ;;
  *)
    ref="${1:-$base_ref_default}"
    work="$root/build/same_behaviour"
    rm -rf "$work"
    mkdir -p "$work"
    git -C "$root" worktree add --detach "$work/base_src" "$ref" >/dev/null
    trap 'git -C "$root" worktree remove --force "$work/base_src" >/dev/null 2>&1 || true' EXIT
    echo "same_behaviour: building $ref and this tree"
    base_fw="$(build_fw "$work/base_src" "$work/base_build")"
    new_fw="$(build_fw "$root" "$work/new_build")"
    echo "same_behaviour: running every scenario with and without SEIKO, twice"
    record "$base_fw" "$work/base" "$work/base_src"
    record "$new_fw" "$work/new"
    compare "$work/base" "$work/new"
    ;;
esac
