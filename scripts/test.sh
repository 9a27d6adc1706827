#!/usr/bin/env bash
# Installs the dependencies, builds, runs every gtest and rostest of embedded_stereo
# (catkin_make run_tests: the hardening and soak rostests among them), the rviz screenshot
# check (test/rviz/rviz_cloud_check.sh), then the nets that need
# builds of their own: scripts/sanitize.sh (ASan + UBSan build of the core tests, the fuzz run
# of the tools' readers and the hardening rostest) and scripts/install_check.sh (the demo and
# a rostest from the install space). Counts the test cases in the result XMLs, prints each
# failure and ends with the line "N passed, N failed, N skipped". Exits non-zero if a test
# failed, if the build failed or if no test ran.
#   scripts/test.sh                 (EMBEDDED_STEREO_NETS=0 skips sanitize and install_check)
set -euo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${EMBEDDED_STEREO_WS:-$REPO/.build_ws}"
export EMBEDDED_STEREO_WS="$WS"
RESULTS="$WS/build/test_results"
# ROS logs of the test runs (rostest masters and nodes) stay in the workspace.
export ROS_HOME="${ROS_HOME:-$WS/ros_home}"

bash "$REPO/scripts/install_deps.sh"

echo "== build (workspace $WS)"
if ! bash "$REPO/scripts/build.sh" all tests; then
  echo "test.sh: the build failed"
  echo "0 passed, 1 failed"
  exit 1
fi

echo "== run tests"
rm -rf "$RESULTS"
# One test at a time (-j1): rostests start their own masters. run_tests does not stop on a
# failing test; the counts below come from the result files it leaves.
set +e
EMBEDDED_STEREO_FORCE_CMAKE=0 EMBEDDED_STEREO_JOBS=1 \
  timeout --kill-after=60 4200 bash "$REPO/scripts/build.sh" run_tests </dev/null
run_status=$?
set -e
if [[ $run_status -ne 0 ]]; then
  echo "test.sh: catkin_make run_tests exited with $run_status"
fi

# rviz under Xvfb: does the 3D view of stereo.launch / playback.launch rviz:=true show the
# cloud? (test/rviz/rviz_cloud_check.sh: four cases, about 50 s; its own time limit 300 s.)
mkdir -p "$RESULTS/rviz"
( set +u; source "$WS/devel/setup.bash"; set -u
  timeout --kill-after=30 360 bash "$REPO/test/rviz/rviz_cloud_check.sh" "$RESULTS/rviz" </dev/null ) \
  || echo "test.sh: test/rviz/rviz_cloud_check.sh failed"
if [[ ! -f "$RESULTS/rviz/rviz.xml" ]]; then
  echo "<?xml version=\"1.0\"?><testsuite name=\"rviz\" tests=\"1\" failures=\"1\"><testcase classname=\"rviz_cloud_check\" name=\"ran\"><failure message=\"no result file: the check did not finish\"/></testcase></testsuite>" > "$RESULTS/rviz/rviz.xml"
fi

# The nets with builds of their own; each writes its JUnit file into $RESULTS/nets (a failing
# net's cases say why, so their exit status is not needed here). The sanitizer net took 520 to
# 1230 s here in recent runs (a 6- to 16-minute ASan build, then the steps; CI's machine has run
# 1.5x slower, up to about 1850 s for it); the build, run_tests and the install check took about
# 1800 s on CI in all on its slowest day (the whole run, net included, took 1319 s at the last
# landing), so a net that hits its 2900 s cap still leaves the whole run inside CI's 90 minutes.
if [[ "${EMBEDDED_STEREO_NETS:-1}" != 0 ]]; then
  mkdir -p "$RESULTS/nets"
  EMBEDDED_STEREO_NET_RESULTS="$RESULTS/nets" timeout --kill-after=60 2900 \
    bash "$REPO/scripts/sanitize.sh" </dev/null || echo "test.sh: scripts/sanitize.sh failed"
  EMBEDDED_STEREO_NET_RESULTS="$RESULTS/nets" timeout --kill-after=60 900 \
    bash "$REPO/scripts/install_check.sh" </dev/null || echo "test.sh: scripts/install_check.sh failed"
  for net in sanitize install; do
    if [[ ! -f "$RESULTS/nets/$net.xml" ]]; then
      echo "<?xml version=\"1.0\"?><testsuite name=\"$net\" tests=\"1\" failures=\"1\"><testcase classname=\"$net\" name=\"ran\"><failure message=\"no result file: the net did not finish (timeout or build failure)\"/></testcase></testsuite>" > "$RESULTS/nets/$net.xml"
    fi
  done
fi

echo "== results ($RESULTS)"
/usr/bin/python3 "$REPO/scripts/count_results.py" "$RESULTS" --run-status "$run_status"
