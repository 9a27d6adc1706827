# The misalignment rig_affine.test gives the synthetic rig's right camera, corrected by
# rectify mode affine: a degree of roll and shifts of a few pixels.
roll_degrees: 1.2
tx: -3.0
ty: 2.5
scale: 1.0
