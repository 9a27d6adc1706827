# Parameters of the Aloe demo (scripts/demo.sh): the Middlebury Aloe pair shipped by Debian's
# opencv-doc is 1282x1110 with ground-truth disparities of 45..211 pixels, so the search
# covers 0..223; everything else is config/default.yaml's value.
window_size: 9
min_disparity: 0
disparity_range: 224
prefilter: xsobel
subpixel: equiangular
left_right_check: true
left_right_max_diff: 1
uniqueness_check: true
uniqueness_ratio: 0.2
