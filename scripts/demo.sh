#!/usr/bin/env bash
# The demo on real data: installs the dependencies, builds, then runs scripts/run_demo (the
# Middlebury Aloe pair of Debian's opencv-doc, played headless through the pipeline) into
# output/demo/: disparity.png, depth.png, points.ply, summary.txt and summary.json, the bag,
# the calibration YAMLs and the ROS logs.
#   scripts/demo.sh            (ends by itself; DEMO_FRAMES=N, DEMO_RATE=HZ to change)
set -euo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${EMBEDDED_STEREO_WS:-$REPO/.build_ws}"
export EMBEDDED_STEREO_WS="$WS"

bash "$REPO/scripts/install_deps.sh"
bash "$REPO/scripts/build.sh"
set +u
source "$WS/devel/setup.bash"
set -u
exec bash "$REPO/scripts/run_demo" "$REPO/output/demo"
