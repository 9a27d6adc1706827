#!/usr/bin/env bash
# Builds embedded_stereo with catkin_make in a workspace inside the repository:
# <repo>/.build_ws (or $EMBEDDED_STEREO_WS) with src/embedded_stereo -> the repository.
#   scripts/build.sh [extra catkin_make arguments, e.g. a target]
# CMake is re-run every time (the build globs src/ and test/ for files);
# EMBEDDED_STEREO_FORCE_CMAKE=0 skips that.
# Does not install packages: scripts/install_deps.sh does (demo.sh and test.sh call both).
set -euo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${EMBEDDED_STEREO_WS:-$REPO/.build_ws}"
JOBS="${EMBEDDED_STEREO_JOBS:-2}"

mkdir -p "$WS/src"
ln -sfn "$REPO" "$WS/src/embedded_stereo"
if [[ -f /opt/ros/noetic/setup.bash ]]; then
  set +u; source /opt/ros/noetic/setup.bash; set -u
fi
cd "$WS"
FORCE=()
if [[ "${EMBEDDED_STEREO_FORCE_CMAKE:-1}" != 0 ]]; then
  FORCE=(--force-cmake)
fi
catkin_make "${FORCE[@]}" -j"$JOBS" -DCMAKE_BUILD_TYPE=Release "$@"
