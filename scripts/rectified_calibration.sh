# Sourced by scripts that make a stereo bag or file source of an already rectified pair
# (benchmark/pipeline_benchmark.sh, test/rviz/rviz_cloud_check.sh):
#   write_rectified_calibration DIR WIDTH HEIGHT FOCAL BASELINE
# writes DIR/left.yaml and DIR/right.yaml, camera_calibration YAMLs of a rectified pinhole pair
# (no distortion, R = I, principal point at the image centre, the right camera's
# P(0,3) = -FOCAL * BASELINE), as camera_info_manager and make_stereo_bag read them.
write_rectified_calibration() {
  local dir=$1 width=$2 height=$3 focal=$4 baseline=$5 side tx cx cy
  cx=$(awk -v w="$width" 'BEGIN { print (w - 1) / 2 }')
  cy=$(awk -v h="$height" 'BEGIN { print (h - 1) / 2 }')
  for side in left right; do
    tx=0
    [[ $side == right ]] && tx=$(awk -v f="$focal" -v b="$baseline" 'BEGIN { print -f * b }')
    cat > "$dir/$side.yaml" <<YAML
image_width: $width
image_height: $height
camera_name: $side
camera_matrix: {rows: 3, cols: 3, data: [$focal, 0, $cx, 0, $focal, $cy, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [$focal, 0, $cx, $tx, 0, $focal, $cy, 0, 0, 0, 1, 0]}
YAML
  done
}
