#!/usr/bin/env bash
# The main job, from a fresh clone: install what is missing, build, run the paper's box-translation
# experiment headless on the simulated arms (with SEIKO, then without it for comparison), print
# the results and write the plots.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./toolchain/setup.sh
cmake --preset dev >/dev/null
cmake --build --preset dev -j "${BIMANUAL_JOBS:-$(nproc)}" --target bimanual_fw
out=build/demo
mkdir -p "$out"
fw=./build/dev/firmware/bimanual_fw
scenario=config/scenarios/box_translation.yaml
echo "== with SEIKO =="
"$fw" --backend sim --scenario "$scenario" --fast --summary "$out/with_seiko.json" --csv "$out/with_seiko"
echo "== without SEIKO (the paper's comparison) =="
"$fw" --backend sim --scenario "$scenario" --fast --no-seiko --summary "$out/without_seiko.json" \
  --csv "$out/without_seiko"
/usr/bin/python3 host_tools/plot/bimanual_plot.py "$out/with_seiko" --out "$out/with_seiko" >/dev/null
/usr/bin/python3 host_tools/plot/bimanual_plot.py "$out/without_seiko" --out "$out/without_seiko" >/dev/null
echo "summaries: $out/{with,without}_seiko.json; plots: $out/{with,without}_seiko/*.png"
