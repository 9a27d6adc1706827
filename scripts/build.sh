#!/usr/bin/env bash
# Builds embedded_stereo with catkin_make in a workspace inside the repository:
# <repo>/.build_ws (or $EMBEDDED_STEREO_WS) with src/embedded_stereo/* -> the repository's
# top-level entries.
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

# The package in the workspace is a folder of links to the repository's top-level entries
# (package.xml copied), not one link to the repository: the workspace sits inside the repository, and a link back
# to it makes every rosrun/rostest (find -L over the package) print "File system loop
# detected". Links are made anew each time, so new top-level entries are picked up.
PKG="$WS/src/embedded_stereo"
[[ -L "$PKG" ]] && rm -f "$PKG"
mkdir -p "$PKG"
find "$PKG" -maxdepth 1 -type l -delete
for entry in "$REPO"/*; do
  name="$(basename "$entry")"
  case "$name" in output) continue ;; esac
  [[ -e "$entry" ]] && ln -sfn "$entry" "$PKG/$name"
done
# package.xml is a copy: catkin installs it, and a link would point from the install space
# back into the repository.
rm -f "$PKG/package.xml"
cp -p "$REPO/package.xml" "$PKG/package.xml"
if [[ -f /opt/ros/noetic/setup.bash ]]; then
  set +u; source /opt/ros/noetic/setup.bash; set -u
fi
cd "$WS"
FORCE=()
if [[ "${EMBEDDED_STEREO_FORCE_CMAKE:-1}" != 0 ]]; then
  FORCE=(--force-cmake)
fi
catkin_make "${FORCE[@]}" -j"$JOBS" -DCMAKE_BUILD_TYPE=Release "$@"
