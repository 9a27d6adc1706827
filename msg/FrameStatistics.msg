# Per-frame statistics of the confidence filter.
Header header
# Pixels in the image, pixels the matcher gave a disparity, pixels kept in `disparity`,
# pixels filled by the fill strategy.
uint32 pixels
uint32 matched
uint32 valid
uint32 filled
# valid / pixels
float32 valid_fraction
# Rejections per confidence check (parallel arrays; a pixel counts for every check it fails).
string[] check_names
uint32[] rejected
# Matching and filtering time for this frame, milliseconds.
float32 matching_time_ms
float32 filter_time_ms
string backend
