#!/usr/bin/env bash
# The simulated robot live in a browser: builds, then runs bimanual_fw (sim backend, real time,
# DDS on loopback) and bimanual_console together, and prints the URL to open. Ctrl-C stops both.
#   toolchain/console.sh [SCENARIO] [CONSOLE OPTIONS...]   (default: config/scenarios/box_translation.yaml)
# The page's two handles are the remote operator's devices (bimanual_fw --haptic dds: the
# scenario's scripted remote operator is replaced); the scenario's station commands and local
# operator still run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scenario="${1:-config/scenarios/box_translation.yaml}"
shift || true
./toolchain/setup.sh
cmake --preset dev >/dev/null
cmake --build --preset dev -j "${BIMANUAL_JOBS:-$(nproc)}" --target bimanual_fw bimanual_console
domain="${BIMANUAL_DOMAIN:-0}"
./build/dev/firmware/bimanual_fw --backend sim --scenario "$scenario" --dds --domain "$domain" \
  --duration 86400 --haptic dds &
fw=$!
trap 'kill "$fw" 2>/dev/null || true' EXIT INT TERM
./build/dev/host_tools/bimanual_console --scenario "$scenario" --domain "$domain" "$@"
