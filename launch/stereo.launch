<!-- The one launch file a robot uses: capture from two cameras (or one side-by-side camera,
     image files, a video, the FPGA's camera interfaces), the whole pipeline of
     launch/pipeline.launch (rectify, disparity, confidence_filter, point_cloud, the rig in
     tf2) in one nodelet manager, and optionally rviz.
       roslaunch embedded_stereo stereo.launch left_device:=/dev/video0 right_device:=/dev/video2 \
           left_camera_info_url:=file:///path/left.yaml right_camera_info_url:=file:///path/right.yaml
       roslaunch embedded_stereo stereo.launch source:=files left_pattern:='/data/left*.png' \
           right_pattern:='/data/right*.png' rate:=5 left_camera_info_url:=... right_camera_info_url:=...
       roslaunch embedded_stereo stereo.launch rectify_mode:=affine affine_file:=/path/affine.yaml
       roslaunch embedded_stereo stereo.launch source:=fpga match_on_device:=true fpga_device:=uio:/dev/uio0 ...
     With source fpga and match_on_device true the pairs are matched on the device where the
     FPGA's cameras wrote them (launch/fpga_stereo.launch: its fpga_stereo nodelet instead of
     capture, rectify, disparity and confidence_filter; the images read out only for their
     subscribers; a rig that needs no rectification).
     Capture starts when something subscribes (the pipeline does, lazily, when its outputs are
     wanted) and stops when nothing does. Every pipeline.launch argument passes through. -->
<launch>
  <arg name="namespace" default="stereo"/>
  <arg name="manager" default="stereo_nodelet_manager"/>
  <!-- Capture: source v4l2 (two devices), side_by_side (one device, both views in a frame),
       files (image-pair sequences or a side-by-side video) or fpga (the FPGA's cameras). -->
  <arg name="source" default="v4l2"/>
  <arg name="left_device" default="/dev/video0"/>
  <arg name="right_device" default="/dev/video1"/>
  <!-- side_by_side: the one device (`device` is the FPGA backend's, as in pipeline.launch) -->
  <arg name="side_by_side_device" default="/dev/video0"/>
  <arg name="width" default="640"/>
  <arg name="height" default="480"/>
  <arg name="rate" default="30"/>
  <arg name="pixel_format" default="yuyv"/>  <!-- grey, yuyv, mjpeg, bayer -->
  <arg name="bayer_pattern" default="grbg"/>
  <arg name="max_skew" default="0.01"/>      <!-- seconds; v4l2 pairs beyond it are dropped -->
  <arg name="left_pattern" default=""/>      <!-- files: glob or printf pattern -->
  <arg name="right_pattern" default=""/>
  <arg name="start_index" default="0"/>
  <arg name="video" default=""/>             <!-- files: a side-by-side video instead -->
  <arg name="loop" default="true"/>
  <arg name="fpga_device" default="model"/>  <!-- fpga: shm:NAME, uio:/dev/uioN or model -->
  <arg name="match_on_device" default="false"/>  <!-- fpga: match the pairs where the cameras wrote them -->
  <arg name="on_device" value="$(eval source == 'fpga' and str(match_on_device).lower() == 'true')"/>
  <arg name="left_frame_id" default="left_camera_optical_frame"/>
  <arg name="right_frame_id" default="right_camera_optical_frame"/>
  <arg name="left_camera_info_url" default=""/>
  <arg name="right_camera_info_url" default=""/>
  <arg name="retry_period" default="1.0"/>
  <!-- files: the first pair waits until both views' subscribers held still this long (s). -->
  <arg name="start_settle" default="1.0"/>
  <!-- calibrated (needs full calibrations), affine (affine_file), or none (rectified input). -->
  <arg name="rectify_mode" default="calibrated"/>
  <!-- rviz with config/stereo.rviz, fixed frame fixed_frame (default the rig's body frame; any
       frame of the tf tree, e.g. base_link with rig_parent_frame:=base_link: the 3D view follows
       the rig frame stereo_rig whatever the fixed frame). -->
  <arg name="rviz" default="false"/>
  <arg name="fixed_frame" default="stereo_rig"/>

  <!-- pipeline.launch arguments, passed through unchanged. -->
  <arg name="manager_output" default="screen"/>
  <arg name="manager_prefix" default=""/>
  <arg name="config" default="$(find embedded_stereo)/config/default.yaml"/>
  <arg name="affine_file" default="$(find embedded_stereo)/config/affine_identity.yaml"/>
  <arg name="monitor_period" default="0"/>
  <arg name="publish_rig" default="true"/>
  <arg name="rig_frame" default="stereo_rig"/>
  <arg name="rig_parent_frame" default=""/>
  <arg name="rig_x" default="0"/>
  <arg name="rig_y" default="0"/>
  <arg name="rig_z" default="0"/>
  <arg name="rig_roll" default="0"/>
  <arg name="rig_pitch" default="0"/>
  <arg name="rig_yaw" default="0"/>
  <arg name="target_frame" default=""/>
  <arg name="transform_timeout" default=""/>
  <arg name="approximate_sync" default=""/>
  <arg name="queue_size" default=""/>
  <arg name="sync_tolerance" default=""/>
  <arg name="backend" default=""/>
  <arg name="device" default=""/>
  <arg name="fallback" default=""/>
  <arg name="device_timeout" default=""/>
  <arg name="emulator" default="false"/>
  <arg name="emulator_args" default=""/>
  <arg name="depth_encoding" default=""/>
  <arg name="max_image_pixels" default=""/>
  <arg name="window_size" default=""/>
  <arg name="min_disparity" default=""/>
  <arg name="disparity_range" default=""/>
  <arg name="prefilter" default=""/>
  <arg name="prefilter_cap" default=""/>
  <arg name="subpixel" default=""/>
  <arg name="threads" default=""/>
  <arg name="cost" default=""/>
  <arg name="aggregation" default=""/>
  <arg name="census_width" default=""/>
  <arg name="census_height" default=""/>
  <arg name="sgm_p1" default=""/>
  <arg name="sgm_p2" default=""/>
  <arg name="sgm_p2_gradient" default=""/>
  <arg name="evidence_small_window" default=""/>
  <arg name="evidence_texture" default=""/>
  <arg name="left_right_check" default=""/>
  <arg name="left_right_max_diff" default=""/>
  <arg name="uniqueness_check" default=""/>
  <arg name="uniqueness_ratio" default=""/>
  <arg name="cost_threshold_check" default=""/>
  <arg name="cost_low" default=""/>
  <arg name="cost_high" default=""/>
  <arg name="multi_window_check" default=""/>
  <arg name="multi_window_max_diff" default=""/>
  <arg name="second_best_check" default=""/>
  <arg name="second_best_max_distance" default=""/>
  <arg name="texture_check" default=""/>
  <arg name="texture_threshold" default=""/>
  <arg name="speckle_check" default=""/>
  <arg name="speckle_size" default=""/>
  <arg name="speckle_range" default=""/>
  <arg name="min_confidence" default=""/>
  <arg name="fill" default=""/>
  <arg name="fill_window_size" default=""/>

  <include if="$(arg on_device)" file="$(find embedded_stereo)/launch/fpga_stereo.launch">
    <arg name="namespace" value="$(arg namespace)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="manager_output" value="$(arg manager_output)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="fpga_device" value="$(arg fpga_device)"/>
    <arg name="width" value="$(arg width)"/>
    <arg name="height" value="$(arg height)"/>
    <arg if="$(eval arg('device_timeout') != '')" name="device_timeout" value="$(arg device_timeout)"/>
    <arg name="retry_period" value="$(arg retry_period)"/>
    <arg name="emulator" value="$(arg emulator)"/>
    <arg name="emulator_args" value="$(arg emulator_args)"/>
    <arg name="left_frame_id" value="$(arg left_frame_id)"/>
    <arg name="right_frame_id" value="$(arg right_frame_id)"/>
    <arg name="left_camera_info_url" value="$(arg left_camera_info_url)"/>
    <arg name="right_camera_info_url" value="$(arg right_camera_info_url)"/>
    <arg name="depth_encoding" value="$(arg depth_encoding)"/>
    <arg name="target_frame" value="$(arg target_frame)"/>
    <arg name="publish_rig" value="$(arg publish_rig)"/>
    <arg name="rig_frame" value="$(arg rig_frame)"/>
    <arg name="rig_parent_frame" value="$(arg rig_parent_frame)"/>
    <arg name="rig_x" value="$(arg rig_x)"/>
    <arg name="rig_y" value="$(arg rig_y)"/>
    <arg name="rig_z" value="$(arg rig_z)"/>
    <arg name="rig_roll" value="$(arg rig_roll)"/>
    <arg name="rig_pitch" value="$(arg rig_pitch)"/>
    <arg name="rig_yaw" value="$(arg rig_yaw)"/>
  </include>

  <group unless="$(arg on_device)" ns="$(arg namespace)">
    <node pkg="nodelet" type="nodelet" name="capture"
          args="load embedded_stereo/capture $(arg manager)" output="screen">
      <param name="source" value="$(arg source)"/>
      <param name="left_device" value="$(arg left_device)"/>
      <param name="right_device" value="$(arg right_device)"/>
      <param name="device" value="$(arg side_by_side_device)"/>
      <param name="width" value="$(arg width)"/>
      <param name="height" value="$(arg height)"/>
      <param name="rate" value="$(arg rate)"/>
      <param name="pixel_format" value="$(arg pixel_format)"/>
      <param name="bayer_pattern" value="$(arg bayer_pattern)"/>
      <param name="max_skew" value="$(arg max_skew)"/>
      <param name="left_pattern" value="$(arg left_pattern)"/>
      <param name="right_pattern" value="$(arg right_pattern)"/>
      <param name="start_index" value="$(arg start_index)"/>
      <param name="video" value="$(arg video)"/>
      <param name="loop" value="$(arg loop)"/>
      <param name="fpga_device" value="$(arg fpga_device)"/>
      <param name="left_frame_id" value="$(arg left_frame_id)"/>
      <param name="right_frame_id" value="$(arg right_frame_id)"/>
      <param name="left_camera_info_url" value="$(arg left_camera_info_url)"/>
      <param name="right_camera_info_url" value="$(arg right_camera_info_url)"/>
      <param name="retry_period" value="$(arg retry_period)"/>
      <param name="start_settle" value="$(arg start_settle)"/>
    </node>
  </group>

  <include unless="$(arg on_device)" file="$(find embedded_stereo)/launch/pipeline.launch">
    <arg name="namespace" value="$(arg namespace)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="true"/>
    <arg name="rectify_mode" value="$(arg rectify_mode)"/>
    <arg name="manager_output" value="$(arg manager_output)"/>
    <arg name="manager_prefix" value="$(arg manager_prefix)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="affine_file" value="$(arg affine_file)"/>
    <arg name="monitor_period" value="$(arg monitor_period)"/>
    <arg name="publish_rig" value="$(arg publish_rig)"/>
    <arg name="rig_frame" value="$(arg rig_frame)"/>
    <arg name="rig_parent_frame" value="$(arg rig_parent_frame)"/>
    <arg name="rig_x" value="$(arg rig_x)"/>
    <arg name="rig_y" value="$(arg rig_y)"/>
    <arg name="rig_z" value="$(arg rig_z)"/>
    <arg name="rig_roll" value="$(arg rig_roll)"/>
    <arg name="rig_pitch" value="$(arg rig_pitch)"/>
    <arg name="rig_yaw" value="$(arg rig_yaw)"/>
    <arg name="target_frame" value="$(arg target_frame)"/>
    <arg name="transform_timeout" value="$(arg transform_timeout)"/>
    <arg name="approximate_sync" value="$(arg approximate_sync)"/>
    <arg name="queue_size" value="$(arg queue_size)"/>
    <arg name="sync_tolerance" value="$(arg sync_tolerance)"/>
    <arg name="backend" value="$(arg backend)"/>
    <arg name="device" value="$(arg device)"/>
    <arg name="fallback" value="$(arg fallback)"/>
    <arg name="device_timeout" value="$(arg device_timeout)"/>
    <arg name="emulator" value="$(arg emulator)"/>
    <arg name="emulator_args" value="$(arg emulator_args)"/>
    <arg name="depth_encoding" value="$(arg depth_encoding)"/>
    <arg name="max_image_pixels" value="$(arg max_image_pixels)"/>
    <arg name="window_size" value="$(arg window_size)"/>
    <arg name="min_disparity" value="$(arg min_disparity)"/>
    <arg name="disparity_range" value="$(arg disparity_range)"/>
    <arg name="prefilter" value="$(arg prefilter)"/>
    <arg name="prefilter_cap" value="$(arg prefilter_cap)"/>
    <arg name="subpixel" value="$(arg subpixel)"/>
    <arg name="threads" value="$(arg threads)"/>
    <arg name="cost" value="$(arg cost)"/>
    <arg name="aggregation" value="$(arg aggregation)"/>
    <arg name="census_width" value="$(arg census_width)"/>
    <arg name="census_height" value="$(arg census_height)"/>
    <arg name="sgm_p1" value="$(arg sgm_p1)"/>
    <arg name="sgm_p2" value="$(arg sgm_p2)"/>
    <arg name="sgm_p2_gradient" value="$(arg sgm_p2_gradient)"/>
    <arg name="evidence_small_window" value="$(arg evidence_small_window)"/>
    <arg name="evidence_texture" value="$(arg evidence_texture)"/>
    <arg name="left_right_check" value="$(arg left_right_check)"/>
    <arg name="left_right_max_diff" value="$(arg left_right_max_diff)"/>
    <arg name="uniqueness_check" value="$(arg uniqueness_check)"/>
    <arg name="uniqueness_ratio" value="$(arg uniqueness_ratio)"/>
    <arg name="cost_threshold_check" value="$(arg cost_threshold_check)"/>
    <arg name="cost_low" value="$(arg cost_low)"/>
    <arg name="cost_high" value="$(arg cost_high)"/>
    <arg name="multi_window_check" value="$(arg multi_window_check)"/>
    <arg name="multi_window_max_diff" value="$(arg multi_window_max_diff)"/>
    <arg name="second_best_check" value="$(arg second_best_check)"/>
    <arg name="second_best_max_distance" value="$(arg second_best_max_distance)"/>
    <arg name="texture_check" value="$(arg texture_check)"/>
    <arg name="texture_threshold" value="$(arg texture_threshold)"/>
    <arg name="speckle_check" value="$(arg speckle_check)"/>
    <arg name="speckle_size" value="$(arg speckle_size)"/>
    <arg name="speckle_range" value="$(arg speckle_range)"/>
    <arg name="min_confidence" value="$(arg min_confidence)"/>
    <arg name="fill" value="$(arg fill)"/>
    <arg name="fill_window_size" value="$(arg fill_window_size)"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find embedded_stereo)/config/stereo.rviz -f $(arg fixed_frame)"/>
</launch>
