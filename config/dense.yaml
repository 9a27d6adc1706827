# Dense preset (issue 3): a disparity at every pixel. Rejects only what a fill is more likely to
# get right than the matcher (left-right inconsistent pixels: occlusions and mismatches; small
# speckles), then fills them with the nearest measured pixel along the diagonals.
# On the four Middlebury scenes its bad-pixel rate (> 1 px, nonocc) is 0.63x that of OpenCV
# StereoSGBM (the issue's anchor) or better on every scene; docs/presets.md has the table and
# how the values were chosen; test/core/preset_quality_test.cpp guards it.
# Flat keys named like the parameters (config/default.yaml lists every key and its range);
# `stereo_match --config config/dense.yaml` reads it, flags after --config override it.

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
left_right_max_diff: 0            # pixels: strict, every inconsistent pixel is filled instead
uniqueness_check: false           # ambiguous pixels are still more often right than a fill
uniqueness_ratio: 0.15
cost_threshold_check: false
cost_low: 0.0
cost_high: 255.0
multi_window_check: false
multi_window_max_diff: 1
second_best_check: false
second_best_max_distance: 2
texture_check: false
texture_threshold: 2.0
speckle_check: true
speckle_size: 200                 # pixels
speckle_range: 2.0                # pixels
min_confidence: 0.0
fill: nearest_diagonal            # the nearest measured pixel on the four diagonals, ties: farther
fill_window_size: 7
