#!/usr/bin/env bash
# toolchain/figures.sh with a given bimanual_fw: every shipped scenario gets both summaries, the
# three plots of each run and the comparison, all real PNG images (2 simulated seconds each),
# written into the test's own temporary directory (removed at exit).
#   figures_test.sh SOURCE_DIR BIMANUAL_FW
set -euo pipefail
src="$1" fw="$2"
out=$(mktemp -d "${TMPDIR:-/tmp}/bimanual_figures.XXXXXX")
trap 'rm -rf "$out"' EXIT
# 2 s of each scenario: the pipeline, not the experiments (test_scenarios asserts those), and
# light enough for a loaded CI machine.
BIMANUAL_FW="$fw" FIGURES_DURATION=2 "$src/toolchain/figures.sh" "$out" >"$out/figures.log" 2>&1 || {
  cat "$out/figures.log"
  exit 1
}
fail=0
for scenario in "$src"/config/scenarios/*.yaml; do
  name="$(basename "$scenario" .yaml)"
  files=("$out/$name/compare.png" "$out/$name/with_seiko.json" "$out/$name/without_seiko.json")
  for variant in with_seiko without_seiko; do
    for plot in object_pose joint_torques contact_forces; do
      files+=("$out/$name/$variant/$plot.png")
    done
  done
  for f in "${files[@]}"; do
    if [[ ! -s "$f" ]]; then
      echo "missing: $f"
      fail=1
    elif [[ "$f" == *.png && "$(head -c 4 "$f" | tail -c 3)" != "PNG" ]]; then
      echo "not a PNG: $f"
      fail=1
    fi
  done
done
[[ $fail -eq 0 ]] && echo "figures for $(ls "$src"/config/scenarios/*.yaml | wc -l) scenarios: ok"
exit $fail
