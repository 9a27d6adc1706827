#!/usr/bin/env bash
# The demo on real data: installs the dependencies, builds, makes a rosbag of the Middlebury
# Aloe pair that Debian's opencv-doc ships (with its ground truth), plays it headless through
# the pipeline (launch/demo.launch) and writes into output/demo/:
#   disparity.png (colour map), depth.png (colour map, near = red), points.ply (binary PLY),
#   summary.txt and summary.json (frames, rates, latency, density, bad-pixel rate), the bag,
#   the calibration YAMLs and the ROS logs.
# The Aloe pair is already rectified; its calibration is not published, so the demo uses
# f = 1000 px, principal point at the image centre and a 0.1 m baseline (depth = 100 / d m).
#   scripts/demo.sh            (ends by itself; DEMO_FRAMES=N, DEMO_RATE=HZ to change)
set -euo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WS="${EMBEDDED_STEREO_WS:-$REPO/.build_ws}"
export EMBEDDED_STEREO_WS="$WS"
OUT="$REPO/output/demo"
DATA=/usr/share/doc/opencv-doc/examples/data
FRAMES="${DEMO_FRAMES:-10}"
RATE="${DEMO_RATE:-1}"
FOCAL=1000
BASELINE=0.1

bash "$REPO/scripts/install_deps.sh"
bash "$REPO/scripts/build.sh"
set +u
source "$WS/devel/setup.bash"
set -u

for f in aloeL.jpg aloeR.jpg aloeGT.png; do
  [[ -f "$DATA/$f" ]] || { echo "demo: $DATA/$f is missing (package opencv-doc)" >&2; exit 1; }
done
rm -rf "$OUT"
mkdir -p "$OUT/calibration"

# Calibration of the rectified Aloe pair (1282 x 1110): same K for both cameras, right
# camera's P(0,3) = -f * baseline.
read -r WIDTH HEIGHT < <(/usr/bin/python3 -c "
import struct, sys
# PNG header of the ground truth: same size as the images
with open('$DATA/aloeGT.png', 'rb') as f:
    f.read(16); print(*struct.unpack('>II', f.read(8)))")
CX=$(/usr/bin/python3 -c "print(($WIDTH - 1) / 2)")
CY=$(/usr/bin/python3 -c "print(($HEIGHT - 1) / 2)")
TX=$(/usr/bin/python3 -c "print(-$FOCAL * $BASELINE)")
for side in left right; do
  tx=0
  [[ $side == right ]] && tx=$TX
  cat > "$OUT/calibration/$side.yaml" <<YAML
# Aloe $side camera (demo calibration: f = $FOCAL px, baseline = $BASELINE m, rectified)
image_width: $WIDTH
image_height: $HEIGHT
camera_name: aloe_$side
camera_matrix:
  rows: 3
  cols: 3
  data: [$FOCAL, 0, $CX, 0, $FOCAL, $CY, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [$FOCAL, 0, $CX, $tx, 0, $FOCAL, $CY, 0, 0, 0, 1, 0]
YAML
done

echo "== bag: $FRAMES frames of Aloe at $RATE Hz"
rosrun embedded_stereo make_stereo_bag --left "$DATA/aloeL.jpg" --right "$DATA/aloeR.jpg" \
  --left-info "$OUT/calibration/left.yaml" --right-info "$OUT/calibration/right.yaml" \
  --rate "$RATE" --loop "$FRAMES" --output "$OUT/aloe.bag"

# A master of our own on a free port, so that nothing else running here is disturbed.
PORT=$(/usr/bin/python3 -c "import socket; s = socket.socket(); s.bind(('127.0.0.1', 0)); print(s.getsockname()[1])")
export ROS_MASTER_URI="http://localhost:$PORT"
export ROS_LOG_DIR="$OUT/logs"
TIMEOUT=$(( 120 + FRAMES * 10 ))
echo "== pipeline (master on port $PORT, at most $TIMEOUT s)"
set +e
timeout --signal=INT --kill-after=30 "$TIMEOUT" \
  roslaunch -p "$PORT" embedded_stereo demo.launch bag:="$OUT/aloe.bag" output_dir:="$OUT" \
    ground_truth:="$DATA/aloeGT.png" frames:="$FRAMES" timeout:=$(( TIMEOUT - 30 )) </dev/null
launch_status=$?
set -e

if [[ ! -f "$OUT/summary.json" ]]; then
  echo "demo: no summary was written (roslaunch exit status $launch_status); logs in $OUT/logs" >&2
  exit 1
fi
echo "== outputs in $OUT"
ls -l "$OUT"
cat "$OUT/summary.txt"
if ! grep -q '"complete": true' "$OUT/summary.json"; then
  echo "demo: not every output arrived (see $OUT/summary.txt and $OUT/logs)" >&2
  exit 1
fi
