#!/usr/bin/env bash
# The install-space net (issue 7): `catkin_make install` of the workspace, then, in an
# environment that knows only the install space (no devel space, no sources on any path):
#   1. every program and file a user runs is installed, and `rosrun` finds them there;
#   2. the demo runs (rosrun embedded_stereo run_demo) and every output arrives;
#   3. one rostest runs from the install space (synthetic_parallel.test).
# One JUnit case per check in $EMBEDDED_STEREO_NET_RESULTS/install.xml (default
# <workspace>/install_check/results), which scripts/test.sh counts. Exits non-zero if a check
# failed. Expects the `tests` target built (scripts/test.sh builds it first): the rostest's
# nodes are installed with the package's tests.
#   scripts/install_check.sh
set -euo pipefail
export PATH=/usr/bin:$PATH

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${EMBEDDED_STEREO_WS:-$REPO/.build_ws}"
INSTALL="$WS/install"
WORK="$WS/install_check"
RESULTS="${EMBEDDED_STEREO_NET_RESULTS:-$WORK/results}"
rm -rf "$WORK" "$INSTALL"
mkdir -p "$WORK" "$RESULTS"

# A clean environment: what a user of the released package has (ROS from /usr).
clean() {
  env -i HOME="$HOME" PATH=/usr/bin:/bin LANG=C.UTF-8 ROS_HOSTNAME=localhost \
    ROS_HOME="$WORK/ros_home" "$@"
}

echo "== install_check: catkin_make install ($INSTALL)"
if ! clean bash "$REPO/scripts/build.sh" tests install > "$WORK/install.log" 2>&1; then
  tail -30 "$WORK/install.log"
  echo "<?xml version=\"1.0\"?><testsuite name=\"install\" tests=\"1\" failures=\"1\"><testcase classname=\"install\" name=\"catkin_make_install\"><failure message=\"catkin_make install failed\"/></testcase></testsuite>" > "$RESULTS/install.xml"
  echo "install_check: catkin_make install failed (log $WORK/install.log)"
  exit 1
fi

# Runs a command with only the install space sourced.
# (setup.bash reads the positional arguments as its own options: they are set aside.)
installed() {
  clean bash -c 'set -e; args=("$@"); set --; source "'"$INSTALL"'/setup.bash"; "${args[@]}"' installed "$@"
}

cases=""
failures=0
check() {  # check NAME COMMAND...
  local name="$1"; shift
  local status=0 started elapsed
  started=$(date +%s)
  echo "== install_check: $name"
  "$@" > "$WORK/$name.log" 2>&1 || status=$?
  elapsed=$(( $(date +%s) - started ))
  if [[ $status -ne 0 ]]; then
    failures=$((failures + 1))
    echo "FAILED install_check $name (exit status $status); log $WORK/$name.log"
    tail -25 "$WORK/$name.log" | sed 's/^/    /'
    local detail
    detail=$(tail -40 "$WORK/$name.log" | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g')
    cases+="<testcase classname=\"install\" name=\"$name\" time=\"$elapsed\"><failure message=\"exit status $status\">$detail</failure></testcase>"
  else
    echo "ok   install_check $name ($elapsed s)"
    cases+="<testcase classname=\"install\" name=\"$name\" time=\"$elapsed\"/>"
  fi
}

# 1. Everything a user runs, found through the install space only.
programs() {
  installed bash -c '
    set -e
    share=$(rospack find embedded_stereo)
    echo "package: $share"
    [[ "$share" == "'"$INSTALL"'/share/embedded_stereo" ]] || { echo "not the install space"; exit 1; }
    case "$ROS_PACKAGE_PATH:$CMAKE_PREFIX_PATH:$LD_LIBRARY_PATH" in
      *devel*|*/src/embedded_stereo*) echo "a devel or source path leaks in: $ROS_PACKAGE_PATH"; exit 1 ;;
    esac
    for program in stereo_match evaluate make_stereo_bag record_outputs stereo_benchmark \
                   plot_evaluation.py run_demo fpga_emulator; do
      path=$(catkin_find --libexec embedded_stereo "$program" | head -1)
      [[ -x "$path" && "$path" == "'"$INSTALL"'"/* ]] || { echo "$program is not installed"; exit 1; }
      echo "$program: $path"
    done
    for file in package.xml nodelet_plugins.xml backend_plugins.xml launch/pipeline.launch \
                launch/playback.launch launch/demo.launch config/default.yaml config/stereo.rviz; do
      [[ -f "$share/$file" ]] || { echo "$file is not installed"; exit 1; }
    done
    outside=$(find "'"$INSTALL"'" -type l ! -lname "'"$INSTALL"'/*" ! -lname "[!/]*" | head -5)
    [[ -z "$outside" ]] || { echo "links out of the install space: $outside"; exit 1; }
    rosrun embedded_stereo stereo_match --help | head -3
    rosrun embedded_stereo make_stereo_bag --help | head -2
    # The plugins resolve from the install space: pluginlib lists both classes.
    python3 -c "
import rospkg, xml.dom.minidom as m
share = rospkg.RosPack().get_path(\"embedded_stereo\")
for xml_file in (\"nodelet_plugins.xml\", \"backend_plugins.xml\"):
    for library in m.parse(share + \"/\" + xml_file).getElementsByTagName(\"library\"):
        print(xml_file, library.getAttribute(\"path\"))"
    [[ -f "'"$INSTALL"'/include/embedded_stereo/hw/fpga_interface.h" ]] || { echo "the generated FPGA header is not installed"; exit 1; }
    for library in libembedded_stereo_nodelets.so libembedded_stereo_backend_plugins.so; do
      [[ -f "'"$INSTALL"'/lib/$library" ]] || { echo "$library is not installed"; exit 1; }
    done'
}
check programs programs

# 2. The demo, as a user of the released package runs it (a short one).
check demo installed env DEMO_FRAMES=3 DEMO_RATE=2 rosrun embedded_stereo run_demo "$WORK/demo"

# 3. A rostest from the install space.
check rostest installed rostest --results-base-dir="$WORK/rostest" embedded_stereo synthetic_parallel.test

echo "<?xml version=\"1.0\"?><testsuite name=\"install\" tests=\"3\" failures=\"$failures\">$cases</testsuite>" > "$RESULTS/install.xml"
if [[ $failures -gt 0 ]]; then
  echo "install_check: $failures check(s) failed"
  exit 1
fi
echo "install_check: the install space runs the tools, the demo and a rostest on its own"
