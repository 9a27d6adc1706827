# Affine rectification of the right image (rectify nodelet `affine` mode, stereo_match --affine,
# written by estimate_affine): p_rect = scale * R(roll) * (p_raw - centre) + centre + (tx, ty),
# pixel coordinates (x right, y down). Every key with its default: the identity. Missing keys
# keep these defaults; unknown keys are refused.
roll_degrees: 0  # rotation about the centre, degrees (+ = clockwise on screen, +x towards +y); |roll| <= 15
tx: 0            # pixels added to the rectified right x (every disparity changes by -tx); |tx| <= width / 4
ty: 0            # pixels added to the rectified right y; |ty| <= height / 4
scale: 1         # scale about the centre (a small focal-length difference of the right camera); 0.8..1.25
centre_x: -1     # centre of rotation and scale, pixels; < 0 = the image centre (width - 1) / 2
centre_y: -1     # likewise, < 0 = (height - 1) / 2
