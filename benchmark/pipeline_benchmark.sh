#!/usr/bin/env bash
# What the whole pipeline costs beyond matching (issue 20): one generated 640x480 stereo bag
# (Debian's Aloe pair resized, bgr8, a rectified calibration: f = 500 px, baseline 0.1 m) played
# through our launch/pipeline.launch and through Debian's stereo_image_proc
# (benchmark/stereo_image_proc.launch), one after the other, both at their defaults, each in a
# nodelet manager of its own, with an external subscriber on disparity and points2
# (benchmark/count_messages.py). Prints, for each: frames in, disparity and points2 out, the
# manager's CPU ms per frame (utime + stime from /proc/PID/stat over the playback), the ratio
# ours / stereo_image_proc; then ours with the bag played at 30 Hz and the fraction of frames
# delivered on both outputs. Not a test: it prints a table (targets: ratio <= 0.5, >= 97 % at 30 Hz).
#   benchmark/pipeline_benchmark.sh [FRAMES]     (default 150 frames, 10 s at 15 Hz)
#   PERF_DIR=DIR: also records a perf profile of each manager during its playback into DIR.
#   KEEP_WORK=1: keeps the bag, the counts and every process's log (the path is printed).
# Needs a built workspace (scripts/build.sh; its devel space is sourced when present) and
# Debian's ros-stereo-image-proc and libstereo-image-proc-dev (scripts/install_deps.sh installs
# them).
set -euo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$REPO/scripts/rectified_calibration.sh"
FRAMES="${1:-150}"
DATA=/usr/share/doc/opencv-doc/examples/data
if [[ -f "$REPO/.build_ws/devel/setup.bash" ]]; then
  set +u; source "$REPO/.build_ws/devel/setup.bash"; set -u
fi
rospack find embedded_stereo >/dev/null 2>&1 || {
  echo "pipeline_benchmark: package embedded_stereo not found: build it (scripts/build.sh) or source its setup.bash" >&2; exit 1; }
rospack find stereo_image_proc >/dev/null 2>&1 || {
  echo "pipeline_benchmark: stereo_image_proc not found: run scripts/install_deps.sh" >&2; exit 1; }
[[ -f "$DATA/aloeL.jpg" ]] || { echo "pipeline_benchmark: $DATA/aloeL.jpg is missing (opencv-doc)" >&2; exit 1; }

WORK="$(mktemp -d /tmp/pipeline_benchmark.XXXXXX)"
cleanup() {
  jobs -p | xargs -r kill -INT 2>/dev/null || true
  sleep 1
  jobs -p | xargs -r kill -KILL 2>/dev/null || true
  [[ -n "${KEEP_WORK:-}" ]] && echo "kept $WORK" || rm -rf "$WORK"
}
trap cleanup EXIT

# ---- the bag: Aloe at 640x480, FRAMES pairs at 15 Hz ----
/usr/bin/python3 - "$DATA" "$WORK" <<'PY'
import sys, cv2
data, work = sys.argv[1:3]
for side, name in (("left", "aloeL.jpg"), ("right", "aloeR.jpg")):
    image = cv2.imread(f"{data}/{name}", cv2.IMREAD_COLOR)
    cv2.imwrite(f"{work}/{side}.png", cv2.resize(image, (640, 480), interpolation=cv2.INTER_AREA))
PY
write_rectified_calibration "$WORK" 640 480 500 0.1
rosrun embedded_stereo make_stereo_bag --left "$WORK/left.png" --right "$WORK/right.png" \
  --left-info "$WORK/left.yaml" --right-info "$WORK/right.yaml" --rate 15 --loop "$FRAMES" \
  --frame-id stereo_optical --right-frame-id stereo_optical \
  --output "$WORK/bench.bag" >/dev/null

# ---- a master of our own on a free port ----
PORT=$(/usr/bin/python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
export ROS_MASTER_URI="http://localhost:$PORT"
export ROS_LOG_DIR="$WORK/logs"
roscore -p "$PORT" >"$WORK/roscore.log" 2>&1 &
for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done

# CPU seconds (user + system, all threads) of process $1 so far.
cpu_seconds() {
  awk -v hz="$(getconf CLK_TCK)" '{ sub(/^.*\) /, ""); print ($12 + $13) / hz }' "/proc/$1/stat"
}

# run NAME RATE_FACTOR LAUNCH...: starts a manager (/stereo/bench_manager), loads the chain
# into it, plays the bag at RATE_FACTOR x 15 Hz with the counter subscribed, and appends
# "NAME frames disparity points2 cpu_ms_per_frame" to $WORK/results.
run() {
  local name=$1 factor=$2
  shift 2
  # (rosrun execs the manager: the job's pid is the manager's.)
  rosrun nodelet nodelet manager __name:=bench_manager __ns:=/stereo >"$WORK/$name.manager.log" 2>&1 &
  local pid=$!
  roslaunch "$@" >"$WORK/$name.launch.log" 2>&1 &
  local launch_job=$!
  /usr/bin/python3 "$REPO/benchmark/count_messages.py" --output "$WORK/$name.counts" \
    /stereo/disparity /stereo/points2 >"$WORK/$name.counter.log" 2>&1 &
  local counter_job=$!
  sleep 8  # nodelets loaded and subscribed, the counter connected
  [[ -r "/proc/$pid/stat" ]] || { echo "pipeline_benchmark: the nodelet manager ended ($WORK/$name.manager.log)" >&2; exit 1; }
  local before after
  local perf_job=""
  if [[ -n "${PERF_DIR:-}" ]]; then
    mkdir -p "$PERF_DIR"
    perf record -q -g -p "$pid" -o "$PERF_DIR/$name.perf.data" >/dev/null 2>&1 &
    perf_job=$!
  fi
  before=$(cpu_seconds "$pid")
  rosbag play --quiet -r "$factor" "$WORK/bench.bag" >/dev/null 2>&1
  sleep 2  # the last frames through the chain
  after=$(cpu_seconds "$pid")
  if [[ -n "$perf_job" ]]; then kill -INT "$perf_job"; wait "$perf_job" || true; fi
  kill -INT "$counter_job"
  wait "$counter_job" || true
  kill -INT "$launch_job" 2>/dev/null || true
  wait "$launch_job" 2>/dev/null || true
  kill -INT "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  local disparity points
  disparity=$(awk '$1 == "/stereo/disparity" { print $2 }' "$WORK/$name.counts")
  points=$(awk '$1 == "/stereo/points2" { print $2 }' "$WORK/$name.counts")
  echo "$name $FRAMES ${disparity:-0} ${points:-0} $(awk -v a="$before" -v b="$after" -v n="$FRAMES" 'BEGIN { printf "%.1f", (b - a) * 1000 / n }')" >>"$WORK/results"
  sleep 1
}

# (stereo_image_proc needs one frame_id for both cameras; our rig nodelet refuses that, and the
# tf tree is no part of the comparison: it is left out.)
MANAGER_ARGS=(start_manager:=false manager:=/stereo/bench_manager publish_rig:=false)
run embedded_stereo 1 embedded_stereo pipeline.launch "${MANAGER_ARGS[@]}"
run stereo_image_proc 1 "$REPO/benchmark/stereo_image_proc.launch" manager:=/stereo/bench_manager
run embedded_stereo@30Hz 2 embedded_stereo pipeline.launch "${MANAGER_ARGS[@]}"

echo "Pipeline at defaults, 640x480 bgr8 bag (Aloe), external subscribers on disparity and points2;"
echo "manager CPU (all threads, /proc) per frame in; $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //')"
printf '%-22s %6s %6s %6s %13s\n' "pipeline" "in" "disp" "points" "CPU ms/frame"
while read -r name frames disparity points cpu; do
  printf '%-22s %6d %6d %6d %13s\n' "$name" "$frames" "$disparity" "$points" "$cpu"
done <"$WORK/results"
ours=$(awk '$1 == "embedded_stereo" { print $5 }' "$WORK/results")
theirs=$(awk '$1 == "stereo_image_proc" { print $5 }' "$WORK/results")
awk -v o="$ours" -v t="$theirs" 'BEGIN { printf "CPU per frame, embedded_stereo / stereo_image_proc at 15 Hz: %.2f (target <= 0.5)\n", o / t }'
awk '$1 == "embedded_stereo@30Hz" { d = $3 < $4 ? $3 : $4; printf "at 30 Hz: %d of %d frames on both outputs, %.1f %% (target >= 97 %%)\n", d, $2, 100 * d / $2 }' "$WORK/results"
