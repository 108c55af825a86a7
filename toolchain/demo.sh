#!/usr/bin/env bash
# The main job, from a fresh clone: install what is missing, build, and run it headless.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./toolchain/setup.sh
cmake --preset dev >/dev/null
cmake --build --preset dev -j "${BIMANUAL_JOBS:-$(nproc)}"
# Until the control loop lands: the robot model of one Panda at the ready pose.
./build/dev/host_tools/bimanual_model --urdf robots/panda/panda.urdf --tip panda_pad_contact \
  --q "0 -0.785398 0 -2.356194 0 1.570796 0.785398"
