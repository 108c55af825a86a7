#!/usr/bin/env bash
# Regenerates every figure of the paper's experiments (like its Figs. 5-8) from the shipped
# scenarios: each config/scenarios/*.yaml is run in --fast mode with SEIKO and with --no-seiko,
# and bimanual_plot draws, per run, the commanded vs adapted object trajectory, the joint torques
# against their actuator and configured limits and the contact forces against the friction bound,
# plus a with/without comparison of the shoulder torques and the object's motion.
#
#   ./toolchain/figures.sh [OUT_DIR]     (default build/figures)
#
# OUT_DIR/<scenario>/{with_seiko,without_seiko}.json   the summaries
# OUT_DIR/<scenario>/{with_seiko,without_seiko}/*.png  object_pose, joint_torques, contact_forces
# OUT_DIR/<scenario>/compare.png                       shoulder torques and object motion, both runs
# BIMANUAL_FW=path/to/bimanual_fw uses that binary instead of building the dev preset's.
# FIGURES_DURATION=S runs every scenario for S simulated seconds only (a quick check of the
# pipeline, as tests/scenarios does; the figures then stop early).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
out="${1:-build/figures}"
fw="${BIMANUAL_FW:-}"
if [[ -z "$fw" ]]; then
  ./toolchain/setup.sh
  cmake --preset dev >/dev/null
  cmake --build --preset dev -j "${BIMANUAL_JOBS:-$(nproc)}" --target bimanual_fw
  fw=./build/dev/firmware/bimanual_fw
fi
plot=host_tools/plot/bimanual_plot.py
mkdir -p "$out"
shopt -s nullglob
scenarios=(config/scenarios/*.yaml)
if [[ ${#scenarios[@]} -eq 0 ]]; then
  echo "figures.sh: no scenario in config/scenarios" >&2
  exit 1
fi
for scenario in "${scenarios[@]}"; do
  name="$(basename "$scenario" .yaml)"
  dir="$out/$name"
  rm -rf "$dir"
  mkdir -p "$dir"
  for variant in with_seiko without_seiko; do
    flags=()
    [[ "$variant" == without_seiko ]] && flags=(--no-seiko)
    [[ -n "${FIGURES_DURATION:-}" ]] && flags+=(--duration "$FIGURES_DURATION")
    echo "== $name, $variant =="
    "$fw" --backend sim --scenario "$scenario" --fast "${flags[@]}" --summary "$dir/$variant.json" \
      --csv "$dir/$variant"
    /usr/bin/python3 "$plot" "$dir/$variant" --out "$dir/$variant" --summary "$dir/$variant.json" \
      >/dev/null
  done
  /usr/bin/python3 "$plot" "$dir/with_seiko" --out "$dir" --summary "$dir/with_seiko.json" \
    --compare "$dir/without_seiko" --other-summary "$dir/without_seiko.json" --compare-only \
    >/dev/null
done
echo "figures: $out/<scenario>/{with_seiko,without_seiko}/*.png, $out/<scenario>/compare.png"
