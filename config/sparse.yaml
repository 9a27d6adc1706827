# Sparse preset (issue 3): only disparities the checks trust, no fill. On the four Middlebury
# scenes its bad-pixel rate among valid pixels (> 1 px, nonocc) is at most 0.45x that of OpenCV
# StereoBM with stereo_image_proc's defaults, at a density at least 1.02x StereoBM's, on every
# scene; docs/presets.md has the table and how the values were chosen;
# test/core/preset_quality_test.cpp guards it.
# Flat keys named like the parameters (config/default.yaml lists every key and its range);
# `stereo_match --config config/sparse.yaml` reads it, flags after --config override it.

# ---- SAD matcher (disparity nodelet) ----
window_size: 11           # pixels
min_disparity: 0          # pixels
disparity_range: 64       # disparities 0..63: covers the four Middlebury scenes (max 55 px)
prefilter: xsobel
prefilter_cap: 8          # grey levels: a low cap weighs edges less than texture (see docs)
subpixel: equiangular
threads: 0

# ---- confidence checks (confidence_filter nodelet) ----
left_right_check: true
left_right_max_diff: 1            # pixels
uniqueness_check: true
uniqueness_ratio: 0.25            # second best must be >= 1.25 x best
cost_threshold_check: false
cost_low: 0.0
cost_high: 255.0
multi_window_check: true          # a 9x9 window must agree within 1 pixel
multi_window_max_diff: 1          # pixels
second_best_check: false
second_best_max_distance: 2
texture_check: false              # costs density on smooth, well matched surfaces (venus)
texture_threshold: 2.0
speckle_check: true
speckle_size: 400                 # pixels
speckle_range: 2.0                # pixels
min_confidence: 0.0
fill: invalidate
fill_window_size: 7
