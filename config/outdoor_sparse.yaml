# Outdoor sparse preset (issue 11): only disparities the checks trust, no fill, for scenes a
# mobile robot sees. The matcher is the dense preset's; stricter checks: left-right within a
# pixel, a 3 % uniqueness margin on the aggregated costs, speckles up to 400 pixels within 1 px.
# On the KITTI and ETH3D frames in ../shared/data/outdoor it keeps more than 0.9x SGBM-3way's
# density at a lower D1 among valid pixels (not yet the issue's 0.5x); docs/presets.md has the
# table, test/core/outdoor_quality_test.cpp guards it.
# `stereo_match --config config/outdoor_sparse.yaml` reads it, flags after --config override it.

# ---- matcher (disparity nodelet) ----
# Census costs (blind to exposure and gain differences between the cameras) aggregated
# semi-globally over 8 paths: long textureless road and walls take their disparity from the
# paths instead of a window. The 9x7 census window is the widest 64-bit code (as the FPGA and
# GPU SGM implementations use); window 1: the census window is the support.
window_size: 1            # pixels: no window sum on top of the census window
min_disparity: 0          # pixels
disparity_range: 128      # disparities 0..127: cars a few metres away on a KITTI-like rig
prefilter: xsobel         # (unused: the census works on the grey levels)
prefilter_cap: 31
subpixel: parabola        # aggregated costs are smooth near the minimum
threads: 0
cost: census
aggregation: sgm8
census_width: 9
census_height: 7
sgm_p1: 10                # about 1/6 of the census's 62 bits: neighbours may step by a pixel
sgm_p2: 200               # about 3 census windows of mismatch: a jump needs evidence
sgm_p2_gradient: 32       # P2 halves at a grey-level step of 32: jumps come cheap at edges

# ---- confidence checks (confidence_filter nodelet) ----
left_right_check: true
left_right_max_diff: 1            # pixels
uniqueness_check: true
uniqueness_ratio: 0.03            # second best (outside best +-1) >= 1.03 x best
cost_threshold_check: false
cost_low: 0.0
cost_high: 255.0
multi_window_check: false         # (needs the SAD block matcher)
multi_window_max_diff: 1
second_best_check: false
second_best_max_distance: 2
texture_check: false
texture_threshold: 2.0
speckle_check: true
speckle_size: 400                 # pixels
speckle_range: 1.0                # pixels
min_confidence: 0.0
fill: invalidate
fill_window_size: 7
