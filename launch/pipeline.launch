<!-- The embedded_stereo nodelet chain in one nodelet manager, topic-compatible with
     stereo_image_proc. In namespace $(arg namespace):
       left|right/image_raw + left|right/camera_info
         -> rectify -> left|right/image_rect, left|right/image_rect_color
         -> disparity -> disparity_raw, matching
         -> confidence_filter -> disparity, confidence, statistics
         -> point_cloud -> points2, depth/image_rect + depth/camera_info
       stereo_rig: the rig's frames in tf2 (from the camera_infos' baseline)
     Parameters: `config` (flat YAML of matching and confidence parameters, as
     config/default.yaml and `stereo_match` with its config option) is loaded into the private namespaces of
     the disparity and confidence_filter nodelets; each parameter arg left at "" keeps the
     YAML's value, any other value overrides it.
     Example: roslaunch embedded_stereo pipeline.launch disparity_range:=128 window_size:=7 -->
<launch>
  <arg name="namespace" default="stereo"/>
  <arg name="manager" default="stereo_nodelet_manager"/>
  <!-- false: load the nodelets into a manager started elsewhere (named `manager`). -->
  <arg name="start_manager" default="true"/>
  <arg name="manager_output" default="screen"/>
  <!-- Command prefix of the manager process (launch-prefix), e.g. "valgrind" or an
       environment for sanitizer builds; "" = none. -->
  <arg name="manager_prefix" default=""/>
  <arg name="config" default="$(find embedded_stereo)/config/default.yaml"/>
  <!-- rectify: calibrated (undistort + rectify from camera_info, as image_proc), none
       (zero-copy pass-through for already rectified input) or affine (thesis 4.5.1: the right
       image turned and shifted by the correction in affine_file, settable at run time with
       dynamic_reconfigure and self-calibrated by the service rectify/estimate_affine; the
       later stages then read left|right/camera_info_rect, consistent with the correction). -->
  <arg name="rectify_mode" default="calibrated"/>
  <arg name="affine_file" default="$(find embedded_stereo)/config/affine_identity.yaml"/>
  <!-- mode affine: re-estimate the correction every monitor_period seconds from live frames
       and warn when the rig has moved (0 = off). -->
  <arg name="monitor_period" default="0"/>
  <!-- The rig in tf2 (stereo_rig nodelet): [rig_parent_frame ->] rig_frame -> left optical ->
       right optical (frame_ids of the camera_infos), the rig's pose in rig_parent_frame given
       by rig_x, rig_y, rig_z (m), rig_roll, rig_pitch, rig_yaw (rad). -->
  <arg name="publish_rig" default="true"/>
  <arg name="rig_frame" default="stereo_rig"/>
  <arg name="rig_parent_frame" default=""/>
  <arg name="rig_x" default="0"/>
  <arg name="rig_y" default="0"/>
  <arg name="rig_z" default="0"/>
  <arg name="rig_roll" default="0"/>
  <arg name="rig_pitch" default="0"/>
  <arg name="rig_yaw" default="0"/>
  <!-- points2 in this tf2 frame ("" = the left optical frame), waiting at most
       transform_timeout seconds for the transform. -->
  <arg name="target_frame" default=""/>
  <arg name="transform_timeout" default=""/>
  <!-- Synchronisation of the disparity and point_cloud inputs (nodelet defaults if ""). -->
  <arg name="approximate_sync" default=""/>
  <arg name="queue_size" default=""/>
  <arg name="sync_tolerance" default=""/>
  <!-- Matching backend plugin: embedded_stereo/cpu or embedded_stereo/fpga (nodelet default
       if ""). The FPGA backend's settings ("" = its defaults): device (uio:/dev/uioN for a
       board, shm:NAME for fpga_emulator, model for the device model in-process), fallback
       (embedded_stereo/cpu or none), device_timeout (seconds per band). emulator:=true starts
       fpga_emulator serving `device` (shm:NAME), with emulator_args: more fpga_emulator
       options, such as its inject option (see `rosrun embedded_stereo fpga_emulator -h`). -->
  <arg name="backend" default=""/>
  <arg name="device" default=""/>
  <arg name="fallback" default=""/>
  <arg name="device_timeout" default=""/>
  <arg name="emulator" default="false"/>
  <arg name="emulator_args" default=""/>
  <!-- REP 118 depth: 32FC1 (metres, NaN invalid) or 16UC1 (millimetres, 0 invalid). -->
  <arg name="depth_encoding" default=""/>
  <!-- Every nodelet refuses frames of more pixels than this (nodelet default if "":
       8388608 = 8 Mi pixels, 3840x2160 fits). -->
  <arg name="max_image_pixels" default=""/>

  <!-- Matcher parameters (disparity nodelet); "" = the value in `config`. -->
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
  <!-- Confidence parameters (confidence_filter nodelet); "" = the value in `config`. -->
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

  <group ns="$(arg namespace)">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)"
          args="manager" output="$(arg manager_output)" launch-prefix="$(arg manager_prefix)"/>

    <!-- The FPGA device without a board: respawned if it ends (its exit fault), as a board
         that comes back; the backend probes it again and resumes on it. -->
    <node if="$(arg emulator)" pkg="embedded_stereo" type="fpga_emulator" name="fpga_emulator"
          args="--device $(arg device) $(arg emulator_args)" respawn="true" respawn_delay="1"
          output="$(arg manager_output)"/>

    <node pkg="nodelet" type="nodelet" name="rectify"
          args="load embedded_stereo/rectify $(arg manager)">
      <param name="mode" value="$(arg rectify_mode)"/>
      <param if="$(eval rectify_mode == 'affine')" name="affine_file" value="$(arg affine_file)"/>
      <param if="$(eval rectify_mode == 'affine')" name="monitor_period" value="$(arg monitor_period)"/>
      <param if="$(eval arg('max_image_pixels') != '')" name="max_image_pixels" value="$(arg max_image_pixels)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="disparity"
          args="load embedded_stereo/disparity $(arg manager)">
      <remap if="$(eval rectify_mode == 'affine')" from="left/camera_info" to="left/camera_info_rect"/>
      <remap if="$(eval rectify_mode == 'affine')" from="right/camera_info" to="right/camera_info_rect"/>
      <rosparam command="load" file="$(arg config)"/>
      <param if="$(eval arg('approximate_sync') != '')" name="approximate_sync" value="$(arg approximate_sync)"/>
      <param if="$(eval arg('queue_size') != '')" name="queue_size" value="$(arg queue_size)"/>
      <param if="$(eval arg('sync_tolerance') != '')" name="sync_tolerance" value="$(arg sync_tolerance)"/>
      <param if="$(eval arg('backend') != '')" name="backend" value="$(arg backend)"/>
      <param if="$(eval arg('device') != '')" name="device" value="$(arg device)"/>
      <param if="$(eval arg('fallback') != '')" name="fallback" value="$(arg fallback)"/>
      <param if="$(eval arg('device_timeout') != '')" name="device_timeout" value="$(arg device_timeout)"/>
      <param if="$(eval arg('max_image_pixels') != '')" name="max_image_pixels" value="$(arg max_image_pixels)"/>
      <param if="$(eval arg('window_size') != '')" name="window_size" value="$(arg window_size)"/>
      <param if="$(eval arg('min_disparity') != '')" name="min_disparity" value="$(arg min_disparity)"/>
      <param if="$(eval arg('disparity_range') != '')" name="disparity_range" value="$(arg disparity_range)"/>
      <param if="$(eval arg('prefilter') != '')" name="prefilter" value="$(arg prefilter)"/>
      <param if="$(eval arg('prefilter_cap') != '')" name="prefilter_cap" value="$(arg prefilter_cap)"/>
      <param if="$(eval arg('subpixel') != '')" name="subpixel" value="$(arg subpixel)"/>
      <param if="$(eval arg('threads') != '')" name="threads" value="$(arg threads)"/>
      <param if="$(eval arg('cost') != '')" name="cost" value="$(arg cost)"/>
      <param if="$(eval arg('aggregation') != '')" name="aggregation" value="$(arg aggregation)"/>
      <param if="$(eval arg('census_width') != '')" name="census_width" value="$(arg census_width)"/>
      <param if="$(eval arg('census_height') != '')" name="census_height" value="$(arg census_height)"/>
      <param if="$(eval arg('sgm_p1') != '')" name="sgm_p1" value="$(arg sgm_p1)"/>
      <param if="$(eval arg('sgm_p2') != '')" name="sgm_p2" value="$(arg sgm_p2)"/>
      <param if="$(eval arg('sgm_p2_gradient') != '')" name="sgm_p2_gradient" value="$(arg sgm_p2_gradient)"/>
      <param if="$(eval arg('evidence_small_window') != '')" name="evidence_small_window" value="$(arg evidence_small_window)"/>
      <param if="$(eval arg('evidence_texture') != '')" name="evidence_texture" value="$(arg evidence_texture)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="confidence_filter"
          args="load embedded_stereo/confidence_filter $(arg manager)">
      <rosparam command="load" file="$(arg config)"/>
      <param if="$(eval arg('max_image_pixels') != '')" name="max_image_pixels" value="$(arg max_image_pixels)"/>
      <param if="$(eval arg('left_right_check') != '')" name="left_right_check" value="$(arg left_right_check)"/>
      <param if="$(eval arg('left_right_max_diff') != '')" name="left_right_max_diff" value="$(arg left_right_max_diff)"/>
      <param if="$(eval arg('uniqueness_check') != '')" name="uniqueness_check" value="$(arg uniqueness_check)"/>
      <param if="$(eval arg('uniqueness_ratio') != '')" name="uniqueness_ratio" value="$(arg uniqueness_ratio)"/>
      <param if="$(eval arg('cost_threshold_check') != '')" name="cost_threshold_check" value="$(arg cost_threshold_check)"/>
      <param if="$(eval arg('cost_low') != '')" name="cost_low" value="$(arg cost_low)"/>
      <param if="$(eval arg('cost_high') != '')" name="cost_high" value="$(arg cost_high)"/>
      <param if="$(eval arg('multi_window_check') != '')" name="multi_window_check" value="$(arg multi_window_check)"/>
      <param if="$(eval arg('multi_window_max_diff') != '')" name="multi_window_max_diff" value="$(arg multi_window_max_diff)"/>
      <param if="$(eval arg('second_best_check') != '')" name="second_best_check" value="$(arg second_best_check)"/>
      <param if="$(eval arg('second_best_max_distance') != '')" name="second_best_max_distance" value="$(arg second_best_max_distance)"/>
      <param if="$(eval arg('texture_check') != '')" name="texture_check" value="$(arg texture_check)"/>
      <param if="$(eval arg('texture_threshold') != '')" name="texture_threshold" value="$(arg texture_threshold)"/>
      <param if="$(eval arg('speckle_check') != '')" name="speckle_check" value="$(arg speckle_check)"/>
      <param if="$(eval arg('speckle_size') != '')" name="speckle_size" value="$(arg speckle_size)"/>
      <param if="$(eval arg('speckle_range') != '')" name="speckle_range" value="$(arg speckle_range)"/>
      <param if="$(eval arg('min_confidence') != '')" name="min_confidence" value="$(arg min_confidence)"/>
      <param if="$(eval arg('fill') != '')" name="fill" value="$(arg fill)"/>
      <param if="$(eval arg('fill_window_size') != '')" name="fill_window_size" value="$(arg fill_window_size)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="point_cloud"
          args="load embedded_stereo/point_cloud $(arg manager)">
      <remap if="$(eval rectify_mode == 'affine')" from="left/camera_info" to="left/camera_info_rect"/>
      <remap if="$(eval rectify_mode == 'affine')" from="right/camera_info" to="right/camera_info_rect"/>
      <param if="$(eval arg('target_frame') != '')" name="target_frame" value="$(arg target_frame)"/>
      <param if="$(eval arg('transform_timeout') != '')" name="transform_timeout" value="$(arg transform_timeout)"/>
      <param if="$(eval arg('approximate_sync') != '')" name="approximate_sync" value="$(arg approximate_sync)"/>
      <param if="$(eval arg('queue_size') != '')" name="queue_size" value="$(arg queue_size)"/>
      <param if="$(eval arg('depth_encoding') != '')" name="depth_encoding" value="$(arg depth_encoding)"/>
      <param if="$(eval arg('max_image_pixels') != '')" name="max_image_pixels" value="$(arg max_image_pixels)"/>
    </node>

    <node if="$(arg publish_rig)" pkg="nodelet" type="nodelet" name="stereo_rig"
          args="load embedded_stereo/stereo_rig $(arg manager)">
      <remap if="$(eval rectify_mode == 'affine')" from="left/camera_info" to="left/camera_info_rect"/>
      <remap if="$(eval rectify_mode == 'affine')" from="right/camera_info" to="right/camera_info_rect"/>
      <param name="base_frame" value="$(arg rig_frame)"/>
      <param name="parent_frame" value="$(arg rig_parent_frame)"/>
      <param name="x" value="$(arg rig_x)"/>
      <param name="y" value="$(arg rig_y)"/>
      <param name="z" value="$(arg rig_z)"/>
      <param name="roll" value="$(arg rig_roll)"/>
      <param name="pitch" value="$(arg rig_pitch)"/>
      <param name="yaw" value="$(arg rig_yaw)"/>
    </node>
  </group>
</launch>
