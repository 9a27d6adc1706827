#!/usr/bin/env bash
# The sanitizer net (issue 7): builds embedded_stereo with AddressSanitizer and
# UndefinedBehaviorSanitizer in a workspace of its own and runs, in that build,
#   1. every gtest of the ROS-free layers (test/core, test/backends: the FPGA device model, its
#      driver and fpga_emulator processes included) but the three *_quality_test ones, which
#      measure the presets on full-size real scenes (minutes under ASan) through the same code
#      that the unit tests run here against their brute-force references (quality_test, the
#      thesis's SAD on Middlebury and Aloe, stays: 4 s under ASan here);
#   2. the fuzz run of the tools' readers (tool_readers_fuzz_test) with
#      EMBEDDED_STEREO_FUZZ_ITERATIONS inputs per reader (default 2000), seeded;
#   3. the hardening rostest (test/rostest/hardening.test), the nodelet manager started with
#      the ASan runtime preloaded (the manager binary is ROS's, the nodelets are ours).
# Any sanitizer report fails its step: reports go to log files that this script checks, as
# well as the exit status. Writes one JUnit case per step into
# $EMBEDDED_STEREO_NET_RESULTS/sanitize.xml (default <workspace>/test_results), which
# scripts/test.sh counts; the steps' logs and own result files go to <workspace>/sanitize_logs.
# Exits non-zero if a step failed.
#   scripts/sanitize.sh            (EMBEDDED_STEREO_SANITIZE_WS: the workspace, default
#                                   <repo>/.build_ws_sanitize)
set -euo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${EMBEDDED_STEREO_SANITIZE_WS:-$REPO/.build_ws_sanitize}"
RESULTS="${EMBEDDED_STEREO_NET_RESULTS:-$WS/test_results}"
LOGS="$WS/sanitize_logs"
REPORTS="$LOGS/reports"
FUZZ_ITERATIONS="${EMBEDDED_STEREO_FUZZ_ITERATIONS:-2000}"
export ROS_HOME="${ROS_HOME:-$WS/ros_home}"
rm -rf "$LOGS"
mkdir -p "$RESULTS" "$REPORTS"
# No result file until the build is done: an earlier run's must not stand for this one.
rm -f "$RESULTS/sanitize.xml"

SANITIZE="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -O1 -g1 (line tables for the reports' stacks): the AVX2 kernel alone compiles in 32 s here,
# against 126 s at -O2 -g. GCC's -Wmaybe-uninitialized misfires inside std::regex under ASan.
OPTIMIZE="-O1 -g1 -Wno-maybe-uninitialized"
# Core and backend gtests, by the names the build gives them (the quality tests left out, see
# above: they took 200 of this net's 1800 s here, and scripts/test.sh caps the net's time).
mapfile -t CORE_TESTS < <(find "$REPO/test/core" "$REPO/test/backends" -name '*_test.cpp' \
                           ! -name '*_quality_test.cpp' -printf '%f\n' | sed 's/\.cpp$//' | sort)
TARGETS=("${CORE_TESTS[@]}" tool_readers_fuzz_test hardening_test_node embedded_stereo_nodelets
         embedded_stereo_backend_plugins fpga_emulator)

echo "== sanitize: build (workspace $WS)"
# One goal (embedded_stereo_target_set, see CMakeLists.txt) rather than the targets as goals:
# make builds goals one after the other, and the test targets alone took 14 minutes on one
# core here.
TARGET_SET="$(IFS=';'; echo "${TARGETS[*]}")"
if ! EMBEDDED_STEREO_WS="$WS" bash "$REPO/scripts/build.sh" -DCMAKE_BUILD_TYPE=Sanitize \
     "-DCMAKE_CXX_FLAGS=$SANITIZE $OPTIMIZE" "-DCMAKE_EXE_LINKER_FLAGS=$SANITIZE" \
     "-DCMAKE_SHARED_LINKER_FLAGS=$SANITIZE" "-DEMBEDDED_STEREO_TARGET_SET=$TARGET_SET" \
     embedded_stereo_target_set; then
  echo "sanitize: the build failed"
  exit 1
fi
set +u
source "$WS/devel/setup.bash"
set -u
BIN="$WS/devel/lib/embedded_stereo"

# Reports: ASan and UBSan write <log_path>.<pid> files; the first report ends the process.
# Leaks are checked in the gtests; the manager (ROS's binary, stopped by a signal) is not.
export ASAN_OPTIONS="log_path=$REPORTS/asan:detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="log_path=$REPORTS/ubsan:print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$REPO/test/sanitizer/lsan.supp:print_suppressions=0"
LIBASAN="$(gcc -print-file-name=libasan.so)"

# One JUnit case per step: failed if the step exited non-zero or left a report. The file is
# rewritten before each step with that step and the ones after it as failures ("did not
# finish"), so a net stopped by test.sh's timeout still counts the steps it finished and names
# the one it was in.
STEPS_XML="$RESULTS/sanitize.xml"
STEP_COUNT=$(( ${#CORE_TESTS[@]} + 2 ))
cases=""
failures=0
done_steps=0
write_steps_xml() {  # write_steps_xml [NAME of the step about to run]
  local pending="" unfinished=$(( STEP_COUNT - done_steps )) later
  later=$unfinished
  if [[ $# -gt 0 && $unfinished -gt 0 ]]; then
    pending="<testcase classname=\"sanitize\" name=\"$1\"><failure message=\"did not finish (timeout?)\"/></testcase>"
    later=$(( unfinished - 1 ))
  fi
  if [[ $later -gt 0 ]]; then
    pending+="<testcase classname=\"sanitize\" name=\"not_run\"><failure message=\"$later later step(s) did not run\"/></testcase>"
  fi
  echo "<?xml version=\"1.0\"?><testsuite name=\"sanitize\" tests=\"$STEP_COUNT\" failures=\"$(( failures + unfinished ))\">$cases$pending</testsuite>" > "$STEPS_XML"
}
step() {  # step NAME COMMAND...
  local name="$1"; shift
  local before after status=0 started elapsed message=""
  write_steps_xml "$name"
  before=$(ls "$REPORTS" | wc -l)
  started=$(date +%s)
  echo "== sanitize: $name"
  "$@" > "$LOGS/$name.log" 2>&1 || status=$?
  elapsed=$(( $(date +%s) - started ))
  after=$(ls "$REPORTS" | wc -l)
  if [[ $status -ne 0 ]]; then message="exit status $status"; fi
  if [[ $after -gt $before ]]; then message="${message:+$message, }sanitizer report"; fi
  tail -3 "$LOGS/$name.log" | sed 's/^/    /'
  if [[ -n "$message" ]]; then
    failures=$((failures + 1))
    echo "FAILED sanitize $name: $message ($elapsed s); log $LOGS/$name.log"
    for report in $(ls -t "$REPORTS" | head -$(( after - before ))); do
      sed 's/^/    /' "$REPORTS/$report" | head -60
    done
    local detail
    detail=$( (tail -40 "$LOGS/$name.log"; for r in $(ls -t "$REPORTS" | head -$(( after - before ))); do
                 head -60 "$REPORTS/$r"; done) | sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g')
    cases+="<testcase classname=\"sanitize\" name=\"$name\" time=\"$elapsed\"><failure message=\"$message\">$detail</failure></testcase>"
  else
    echo "ok   sanitize $name ($elapsed s)"
    cases+="<testcase classname=\"sanitize\" name=\"$name\" time=\"$elapsed\"/>"
  fi
  done_steps=$(( done_steps + 1 ))
  write_steps_xml
}

for t in "${CORE_TESTS[@]}"; do
  step "$t" "$BIN/$t" --gtest_output="xml:$LOGS/$t.xml"
done
step tool_readers_fuzz_test env EMBEDDED_STEREO_FUZZ_ITERATIONS="$FUZZ_ITERATIONS" \
  EMBEDDED_STEREO_FUZZ_DUMP="$LOGS" "$BIN/tool_readers_fuzz_test" \
  --gtest_output="xml:$LOGS/tool_readers_fuzz_test.xml"
# The manager is started by roslaunch from the launch-prefix; its own leak check is off.
MANAGER_PREFIX="env LD_PRELOAD=$LIBASAN ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=1/detect_leaks=0}"
step hardening_rostest rostest --results-base-dir="$LOGS/rostest" embedded_stereo hardening.test \
  manager_prefix:="$MANAGER_PREFIX"

write_steps_xml
if [[ $failures -gt 0 ]]; then
  echo "sanitize: $failures step(s) failed"
  exit 1
fi
echo "sanitize: every step ran clean under ASan + UBSan"
