#!/usr/bin/env bash
# Does rviz show the cloud at start-up? For each case below, runs the launch file with
# rviz:=true (config/stereo.rviz) under Xvfb (software OpenGL), waits until /stereo/points2 is
# published and rviz has drawn, grabs the screen (imagemagick's import), crops rviz's 3D view
# (its render window, found with xwininfo -tree) and measures the fraction of its pixels that
# are not the config's background colour. A case passes when that fraction reaches THRESHOLD.
#   stereo_defaults   stereo.launch source:=files (6 half-size Aloe pairs, f = 500 px, baseline
#                     0.1 m: the scene is 0.5 to 2 m ahead), the rviz defaults
#   stereo_base_link  the same with fixed_frame:=base_link rig_parent_frame:=base_link
#   playback_defaults playback.launch on a bag of the same pairs (make_stereo_bag, looped), the
#                     rviz defaults
#   playback_base_link the same with fixed_frame:=base_link rig_parent_frame:=base_link
# Writes RESULTS_DIR/rviz.xml (JUnit, one testcase per case), the screenshots
# RESULTS_DIR/rviz_<case>.png (whole screen) and rviz_<case>_view.png (the 3D view), and the ROS
# logs under RESULTS_DIR/rviz_logs/<case>.
#   test/rviz/rviz_cloud_check.sh RESULTS_DIR      (needs a sourced devel or install setup.bash)
# Needs rviz, xvfb (Xvfb), imagemagick (import, convert), x11-utils (xwininfo), opencv-doc (the
# Aloe pair); a missing one fails every case with its name. Environment: RVIZ_CHECK_THRESHOLD
# (default 0.30), RVIZ_CHECK_TIME_LIMIT (seconds for all cases, default 300; a case that
# cannot start inside it fails as not run).
# Exit status: 0 when every case passed, 1 otherwise.
set -uo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME="${ROS_HOSTNAME:-localhost}"
source "$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/scripts/rectified_calibration.sh"

RESULTS="$(realpath -m "${1:?usage: rviz_cloud_check.sh RESULTS_DIR}")"
THRESHOLD="${RVIZ_CHECK_THRESHOLD:-0.30}"
TIME_LIMIT="${RVIZ_CHECK_TIME_LIMIT:-300}"
BACKGROUND="rgb(48,48,48)"   # config/stereo.rviz's Background Color
FUZZ="3%"                    # colour distance still counted as background
POINTS_WAIT=60               # s: launch until the first points2
DRAW_WAIT=25                 # s: first points2 until the 3D view must be mostly cloud
ALOE=/usr/share/doc/opencv-doc/examples/data
CASES=(stereo_defaults stereo_base_link playback_defaults playback_base_link)

mkdir -p "$RESULTS"
rm -f "$RESULTS/rviz.xml" "$RESULTS"/rviz_*.png
rm -rf "$RESULTS/rviz_logs"
WORK="$(mktemp -d /tmp/rviz_cloud_check.XXXXXX)"
START=$SECONDS

declare -A RESULT MESSAGE DURATION
XVFB_PID=""
LAUNCH_PID=""

log() { echo "rviz_cloud_check: $*" >&2; }

xml_escape() {
  printf '%s' "$1" | sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' -e 's/"/\&quot;/g'
}

write_results() {
  local failures=0 name body=""
  for name in "${CASES[@]}"; do
    local result="${RESULT[$name]:-fail}" message="${MESSAGE[$name]:-not run}"
    body+="  <testcase classname=\"rviz_cloud_check\" name=\"$name\" time=\"${DURATION[$name]:-0}\">"
    if [[ $result == pass ]]; then
      body+="<system-out>$(xml_escape "$message")</system-out>"
    else
      failures=$((failures + 1))
      body+="<failure message=\"$(xml_escape "$message")\"/>"
    fi
    body+=$'</testcase>\n'
  done
  printf '<?xml version="1.0" encoding="UTF-8"?>\n<testsuite name="rviz_cloud_check" tests="%d" failures="%d" errors="0" time="%d">\n%s</testsuite>\n' \
    "${#CASES[@]}" "$failures" "$((SECONDS - START))" "$body" > "$RESULTS/rviz.xml"
  for name in "${CASES[@]}"; do
    log "${RESULT[$name]:-fail} $name: ${MESSAGE[$name]:-not run}"
  done
  log "$((${#CASES[@]} - failures)) of ${#CASES[@]} cases passed in $((SECONDS - START)) s ($RESULTS/rviz.xml)"
  return $((failures > 0))
}

fail_all() {
  local name
  for name in "${CASES[@]}"; do RESULT[$name]=fail; MESSAGE[$name]="$1"; done
}

# Every process below roslaunch, by id (roslaunch puts its nodes in sessions of their own, so
# they are not in its process group).
descendants() {
  local child
  for child in $(pgrep -P "$1" 2>/dev/null); do
    echo "$child"
    descendants "$child"
  done
}

stop_launch() {
  [[ -n $LAUNCH_PID ]] || return 0
  local pids i
  pids="$(descendants "$LAUNCH_PID")"
  kill -INT "$LAUNCH_PID" 2>/dev/null
  for ((i = 0; i < 100; i++)); do
    kill -0 "$LAUNCH_PID" 2>/dev/null || break
    sleep 0.2
  done
  kill -KILL "$LAUNCH_PID" 2>/dev/null
  wait "$LAUNCH_PID" 2>/dev/null
  # Whatever roslaunch left behind (it waits --sigint-timeout, then kills; this is a backstop).
  for i in $pids; do kill -KILL "$i" 2>/dev/null; done
  LAUNCH_PID=""
}

cleanup() {
  stop_launch
  if [[ -n $XVFB_PID ]]; then
    kill -TERM "$XVFB_PID" 2>/dev/null
    wait "$XVFB_PID" 2>/dev/null
    XVFB_PID=""
  fi
  rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# --- what the check needs ------------------------------------------------------------------
missing=()
command -v rviz >/dev/null || missing+=("rviz (package rviz)")
command -v Xvfb >/dev/null || missing+=("Xvfb (package xvfb)")
command -v import >/dev/null && command -v convert >/dev/null || missing+=("import, convert (package imagemagick)")
command -v xwininfo >/dev/null || missing+=("xwininfo (package x11-utils)")
[[ -f $ALOE/aloeL.jpg && -f $ALOE/aloeR.jpg ]] || missing+=("the Aloe pair $ALOE/aloe[LR].jpg (package opencv-doc)")
command -v roslaunch >/dev/null && rospack find embedded_stereo >/dev/null 2>&1 ||
  missing+=("roslaunch and the package embedded_stereo (source its devel or install setup.bash)")
if [[ ${#missing[@]} -gt 0 ]]; then
  fail_all "not installed: $(IFS=,; echo "${missing[*]}")"
  write_results
  exit 1
fi

# --- the data: 6 half-size Aloe pairs (640 x 552, as capture_pipeline_test_node --prepare), their
# calibration (rectified, f = 500 px, principal point at the centre, baseline 0.1 m) and a bag
DATA="$WORK/data"
mkdir -p "$DATA"
prepare() {
  local i side
  for side in L R; do
    convert "$ALOE/aloe$side.jpg" -resize 50% -crop 640x552+0+0 +repage "$DATA/$side.png" || return 1
  done
  for ((i = 0; i < 6; i++)); do
    cp "$DATA/L.png" "$(printf '%s/left%04d.png' "$DATA" "$i")" &&
      cp "$DATA/R.png" "$(printf '%s/right%04d.png' "$DATA" "$i")" || return 1
  done
  write_rectified_calibration "$DATA" 640 552 500 0.1 || return 1
  local pairs=()
  for ((i = 0; i < 6; i++)); do
    pairs+=(--left "$(printf '%s/left%04d.png' "$DATA" "$i")" --right "$(printf '%s/right%04d.png' "$DATA" "$i")")
  done
  rosrun embedded_stereo make_stereo_bag "${pairs[@]}" --left-info "$DATA/left.yaml" \
    --right-info "$DATA/right.yaml" --rate 2 --loop 2 --output "$DATA/aloe.bag" >"$WORK/make_stereo_bag.log" 2>&1
}
if ! prepare; then
  fail_all "preparing the data failed: $(tail -n 3 "$WORK/make_stereo_bag.log" 2>/dev/null | tr '\n' ' ')"
  write_results
  exit 1
fi

# --- the display ---------------------------------------------------------------------------
Xvfb -displayfd 5 -screen 0 1600x1000x24 -nolisten tcp -noreset 5>"$WORK/display" >"$WORK/xvfb.log" 2>&1 &
XVFB_PID=$!
for ((i = 0; i < 100; i++)); do
  [[ -s $WORK/display ]] && break
  kill -0 "$XVFB_PID" 2>/dev/null || break
  sleep 0.1
done
if [[ ! -s $WORK/display ]]; then
  fail_all "Xvfb did not start: $(tail -n 3 "$WORK/xvfb.log" | tr '\n' ' ')"
  write_results
  exit 1
fi
export DISPLAY=":$(head -n 1 "$WORK/display")"
export LIBGL_ALWAYS_SOFTWARE=1
export QT_X11_NO_MITSHM=1
log "Xvfb on $DISPLAY"

# rviz's 3D view on the screen as WxH+X+Y: the largest render window (Ogre's, no name) under
# rviz's main window; empty while rviz has no window.
render_geometry() {
  local id
  id="$(xwininfo -root -children 2>/dev/null | awk '/ - RViz"|"RViz"/ { split($(NF-1), s, /[x+]/); if (s[1] > 200) { print $1; exit } }')"
  [[ -n $id ]] || return 0
  xwininfo -id "$id" -tree 2>/dev/null | awk '
    /\(has no name\)/ {
      split($(NF-1), s, /[x+]/); split($NF, p, /\+/)
      if (s[1] * s[2] > best) { best = s[1] * s[2]; g = s[1] "x" s[2] "+" p[2] "+" p[3] }
    }
    END { if (best > 0) print g }'
}

# Fraction of the 3D view's pixels that are not background (screenshot $1 -> crop $2).
cloud_fraction() {
  local geometry
  geometry="$(render_geometry)"
  [[ -n $geometry ]] || return 1
  import -window root "$1" 2>/dev/null || return 1
  convert "$1" -crop "$geometry" +repage "$2" || return 1
  convert "$2" -alpha off -fuzz "$FUZZ" -transparent "$BACKGROUND" -alpha extract \
    -format '%[fx:mean]' info:
}

free_port() {
  /usr/bin/python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])"
}

# run_case NAME LAUNCH_FILE ARGS...: one attempt, and up to three more when rviz itself crashed
# (rviz 1.14 with Ogre 1.12 sometimes aborts while it creates its render windows, an assertion
# in Ogre::RenderTarget::_updateViewport, before it draws anything: about 1 start in 6 with
# the pipeline running on a loaded host, so a case fails on that alone about once in 1300).
run_case() {
  local name="$1" attempt
  local case_start=$SECONDS
  for attempt in 1 2 3 4; do
    if ((SECONDS - START + POINTS_WAIT + DRAW_WAIT > TIME_LIMIT)); then
      if ((attempt == 1)); then
        RESULT[$name]=fail; MESSAGE[$name]="not run: the check's time limit ($TIME_LIMIT s) was spent"
      fi
      break
    fi
    RVIZ_DIED=0
    run_attempt "$attempt" "$@"
    [[ ${RESULT[$name]} == pass || $RVIZ_DIED == 0 ]] && break
    log "$name: rviz crashed (attempt $attempt)"
  done
  DURATION[$name]=$((SECONDS - case_start))
  log "$name: ${RESULT[$name]} (${DURATION[$name]} s): ${MESSAGE[$name]}"
}

rviz_crashed() { grep -q 'rviz-[0-9]*\] process has died' "$1/roslaunch.log"; }

# run_attempt ATTEMPT NAME LAUNCH_FILE ARGS...
run_attempt() {
  local attempt="$1" name="$2" launch="$3"
  shift 3
  local port logs="$RESULTS/rviz_logs/$name"
  ((attempt > 1)) && logs+="_$attempt"
  port="$(free_port)"
  mkdir -p "$logs"
  export ROS_MASTER_URI="http://localhost:$port"
  export ROS_LOG_DIR="$logs"
  log "$name: roslaunch -p $port embedded_stereo $launch $*"
  roslaunch -p "$port" --sigint-timeout=5 --sigterm-timeout=2 embedded_stereo "$launch" \
    "$@" rviz:=true </dev/null >"$logs/roslaunch.log" 2>&1 &
  LAUNCH_PID=$!

  # The first points2 (rviz's subscription starts the lazy pipeline).
  local points=0 deadline=$((SECONDS + POINTS_WAIT))
  while ((SECONDS < deadline)) && kill -0 "$LAUNCH_PID" 2>/dev/null; do
    if timeout 5 rostopic echo -n 1 --noarr /stereo/points2 >/dev/null 2>&1; then
      points=1
      break
    fi
    sleep 1
  done

  local fraction="" best=0 shot="$RESULTS/rviz_$name.png" view="$RESULTS/rviz_${name}_view.png" passed=0
  rm -f "$shot" "$view"
  if ((points)); then
    # Until the 3D view is mostly cloud, or DRAW_WAIT is up: the last screenshot stays.
    deadline=$((SECONDS + DRAW_WAIT))
    while ((SECONDS < deadline)) && kill -0 "$LAUNCH_PID" 2>/dev/null; do
      sleep 2
      rviz_crashed "$logs" && break
      fraction="$(cloud_fraction "$WORK/shot.png" "$WORK/view.png")" || { fraction=""; continue; }
      cp "$WORK/shot.png" "$shot"; cp "$WORK/view.png" "$view"
      best="$fraction"
      if awk -v f="$fraction" -v t="$THRESHOLD" 'BEGIN { exit !(f >= t) }'; then
        passed=1
        break
      fi
    done
  fi
  local rviz_died=""
  if rviz_crashed "$logs"; then
    RVIZ_DIED=1
    rviz_died=" (rviz died, attempt $attempt, see $logs/roslaunch.log)"
  fi
  stop_launch

  local percent
  percent="$(awk -v f="$best" 'BEGIN { printf "%.1f", 100 * f }')"
  if ((passed)); then
    RESULT[$name]=pass
    MESSAGE[$name]="3D view ${percent} % cloud (>= $(awk -v t="$THRESHOLD" 'BEGIN { printf "%g", 100 * t }') %), $shot"
  elif ((!points)); then
    RESULT[$name]=fail
    MESSAGE[$name]="no /stereo/points2 within $POINTS_WAIT s$rviz_died; see $logs/roslaunch.log"
  elif [[ -z $fraction && ! -f $shot ]]; then
    RESULT[$name]=fail
    MESSAGE[$name]="no rviz 3D view on $DISPLAY within $DRAW_WAIT s of the first points2$rviz_died"
  else
    RESULT[$name]=fail
    MESSAGE[$name]="3D view only ${percent} % cloud after $DRAW_WAIT s (needs $(awk -v t="$THRESHOLD" 'BEGIN { printf "%g", 100 * t }') %): the view misses the cloud$rviz_died; see $shot"
  fi
}

FILES_ARGS=(source:=files "left_pattern:=$DATA/left%04d.png" "right_pattern:=$DATA/right%04d.png"
  "left_camera_info_url:=file://$DATA/left.yaml" "right_camera_info_url:=file://$DATA/right.yaml" rate:=2)
run_case stereo_defaults stereo.launch "${FILES_ARGS[@]}"
run_case stereo_base_link stereo.launch "${FILES_ARGS[@]}" fixed_frame:=base_link rig_parent_frame:=base_link
run_case playback_defaults playback.launch "bag:=$DATA/aloe.bag" loop:=true
run_case playback_base_link playback.launch "bag:=$DATA/aloe.bag" loop:=true fixed_frame:=base_link rig_parent_frame:=base_link

write_results
