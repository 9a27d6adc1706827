<library path="lib/libembedded_stereo_nodelets">
  <class name="embedded_stereo/capture" type="embedded_stereo::CaptureNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      A stereo source (two V4L2 devices, one side-by-side device, image-pair files or a
      side-by-side video, the FPGA's cameras) to left|right/image_raw and left|right/camera_info
      (camera_info_manager, left|right/set_camera_info), both views with the pair's stamp.
    </description>
  </class>
  <class name="embedded_stereo/fpga_stereo" type="embedded_stereo::FpgaStereoNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      The FPGA's cameras matched on the device where they lie (compact mode, nothing uploaded):
      disparity (checked on the device), left|right/camera_info, and left|right/image_rect,
      left/image_rect_color only while subscribed. Stands for capture, rectify, disparity and
      confidence_filter when the cameras are wired to the FPGA.
    </description>
  </class>
  <class name="embedded_stereo/rectify" type="embedded_stereo::RectifyNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      left|right/image_raw (+ camera_info) to left|right/image_rect (mono8) and image_rect_color;
      mode none (zero-copy pass-through), calibrated (undistort and rectify) or affine (the
      right image turned and shifted, with left|right/camera_info_rect and ~estimate_affine).
    </description>
  </class>
  <class name="embedded_stereo/disparity" type="embedded_stereo::DisparityNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      Synchronized left|right/image_rect + camera_info to disparity_raw (winner-take-all
      stereo_msgs/DisparityImage) and matching (per-pixel evidence), with a pluginlib backend.
    </description>
  </class>
  <class name="embedded_stereo/confidence_filter" type="embedded_stereo::ConfidenceFilterNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      matching to the final disparity, a confidence image (32FC1 in [0, 1]) and statistics.
    </description>
  </class>
  <class name="embedded_stereo/point_cloud" type="embedded_stereo::PointCloudNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      disparity + left/image_rect_color + camera_infos to points2 (organized PointCloud2 x, y,
      z, rgb) and depth (REP 118, 32FC1 metres or 16UC1 millimetres).
    </description>
  </class>
  <class name="embedded_stereo/stereo_rig" type="embedded_stereo::StereoRigNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      The rig's frames as tf2 static transforms: [parent_frame ->] base_frame -> left optical
      -> right optical, from left|right/camera_info (baseline) and the rig's pose parameters.
    </description>
  </class>
</library>
