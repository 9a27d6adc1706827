# Default matching and confidence parameters of embedded_stereo: equal to the core defaults
# (MatcherOptions, ConfidenceOptions; test/tools/config_files_test.cpp checks it).
# launch/pipeline.launch loads this file into the disparity and confidence_filter nodelets;
# `stereo_match --config FILE` reads the same keys. Flat keys, named like the parameters.

# ---- matcher (disparity nodelet) ----
window_size: 9            # side of the square window, pixels: odd, 3..21 (1 with census or sgm)
min_disparity: 0          # smallest disparity searched, pixels (may be negative)
disparity_range: 64       # number of disparities searched, >= 1
prefilter: xsobel         # none | gaussian | log | xsobel
prefilter_cap: 31         # clamp of the xsobel prefilter, grey levels: 1..63
subpixel: equiangular     # off | equiangular | parabola
threads: 0                # worker threads, 0 = all cores
cost: sad                 # sad | census | census_sad (per-pixel matching cost)
aggregation: window       # window | sgm4 | sgm8 (semi-global over 4 or 8 paths)
census_width: 9           # census window, pixels: odd 3..9, at most 65 pixels (9x7)
census_height: 7
sgm_p1: 8                 # semi-global penalty of a 1-pixel disparity change, cost units
sgm_p2: 96                # ... of a larger jump: sgm_p1 < sgm_p2 <= 8191
sgm_p2_gradient: 0        # grey levels at which P2 halves (adapted to edges); 0 = fixed P2

# ---- confidence checks (confidence_filter nodelet) ----
left_right_check: true
left_right_max_diff: 1            # pixels
uniqueness_check: true
uniqueness_ratio: 0.2             # second best must be >= best * (1 + ratio)
cost_threshold_check: false
cost_low: 0.0                     # mean absolute difference per window pixel, grey levels
cost_high: 255.0
multi_window_check: false
multi_window_max_diff: 1          # pixels
second_best_check: false
second_best_max_distance: 2       # pixels
texture_check: false
texture_threshold: 2.0            # window standard deviation, grey levels
speckle_check: false
speckle_size: 100                 # pixels
speckle_range: 2.0                # pixels
min_confidence: 0.0               # 0..1
fill: invalidate                  # invalidate | previous | nearest | nearest_diagonal | weighted | background
fill_window_size: 7               # pixels, odd
