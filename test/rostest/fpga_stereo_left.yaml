# The fpga_stereo rostest's left camera: an aligned rig of the emulator's test-pattern cameras
# (160x120, f = 200 px, baseline 0.1 m), rectified as it comes (fpga_stereo.test).
image_width: 160
image_height: 120
camera_name: left
camera_matrix: {rows: 3, cols: 3, data: [200, 0, 80, 0, 200, 60, 0, 0, 1]}
distortion_model: plumb_bob
distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}
rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}
projection_matrix: {rows: 3, cols: 4, data: [200, 0, 80, 0, 0, 200, 60, 0, 0, 0, 1, 0]}
