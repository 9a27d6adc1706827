# Per-pixel evidence of one matching pass (embedded_stereo::MatchingEvidence), for the
# confidence filter and other consumers downstream. All images have the left image's size.
# Disparities are pixel disparities d = x_l - x_r (no principal-point offset applied).
Header header

# Winner-take-all disparity, 16SC1 fixed point: pixels = value / subpixel_scale.
# -32768 marks an invalid pixel in every 16SC1 plane.
sensor_msgs/Image disparity
int32 subpixel_scale
# Integer disparity of the best SAD (16SC1) and its SAD (32SC1; 2147483647 = none).
sensor_msgs/Image best_disparity
sensor_msgs/Image best_cost
# Best match outside best_disparity +-1: disparity (16SC1) and SAD (32SC1).
sensor_msgs/Image second_disparity
sensor_msgs/Image second_cost
# Right-referenced best disparity, indexed by right-image column (16SC1).
sensor_msgs/Image right_disparity
# Optional planes (empty image when not computed): integer disparity with a window 2
# smaller (16SC1), and left window variance in grey levels^2 (32FC1, NaN outside).
sensor_msgs/Image small_window_disparity
sensor_msgs/Image texture

# Matching parameters that produced it.
int32 min_disparity
int32 disparity_range
int32 window_size
bool subpixel

# Calibration of the pair the disparities refer to (for f, T and cx_l - cx_r downstream).
sensor_msgs/CameraInfo left_info
sensor_msgs/CameraInfo right_info

# Backend that matched and its compute time.
string backend
float32 compute_time_ms
