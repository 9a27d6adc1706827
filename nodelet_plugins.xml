<library path="lib/libembedded_stereo_nodelets">
  <class name="embedded_stereo/rectify" type="embedded_stereo::RectifyNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      left|right/image_raw (+ camera_info) to left|right/image_rect (mono8) and image_rect_color;
      mode none (zero-copy pass-through) or calibrated (undistort and rectify).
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
</library>
