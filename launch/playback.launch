<!-- Plays a stereo bag (topics /$(arg namespace)/left|right/image_raw and camera_info, as
     make_stereo_bag writes them) into launch/pipeline.launch.
       roslaunch embedded_stereo playback.launch bag:=/path/to/stereo.bag [rviz:=true]
     Every pipeline.launch argument can be given here too (e.g. disparity_range:=128). -->
<launch>
  <arg name="bag"/>
  <arg name="namespace" default="stereo"/>
  <!-- rosbag play (node name "player"): speed factor, loop forever, publish /clock (and set
       /use_sim_time), wait for a subscriber on every topic before playing, seconds to wait
       after advertising. -->
  <arg name="rate" default="1.0"/>
  <arg name="loop" default="false"/>
  <arg name="clock" default="false"/>
  <arg name="wait_for_subscribers" default="false"/>
  <arg name="delay" default="1.0"/>
  <!-- Start paused (resume with the /player/pause_playback service or the space key). -->
  <arg name="pause" default="false"/>
  <!-- rviz with config/stereo.rviz (points2 and the images), fixed frame fixed_frame: default
       the rig's body frame (rig_frame, published by the stereo_rig nodelet whatever frame_ids the
       bag's camera_infos carry); any frame of the tf tree works, the 3D view follows the rig
       frame stereo_rig. -->
  <arg name="rviz" default="false"/>
  <arg name="fixed_frame" default="stereo_rig"/>

  <!-- pipeline.launch arguments, passed through unchanged. -->
  <arg name="start_manager" default="true"/>
  <arg name="manager" default="stereo_nodelet_manager"/>
  <arg name="config" default="$(find embedded_stereo)/config/default.yaml"/>
  <arg name="rectify_mode" default="calibrated"/>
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
  <arg name="manager_prefix" default=""/>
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

  <param if="$(arg clock)" name="/use_sim_time" value="true"/>

  <include file="$(find embedded_stereo)/launch/pipeline.launch">
    <arg name="namespace" value="$(arg namespace)"/>
    <arg name="start_manager" value="$(arg start_manager)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="rectify_mode" value="$(arg rectify_mode)"/>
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
    <arg name="manager_prefix" value="$(arg manager_prefix)"/>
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

  <arg if="$(arg loop)" name="loop_flag" value="--loop"/>
  <arg unless="$(arg loop)" name="loop_flag" value=""/>
  <arg if="$(arg clock)" name="clock_flag" value="--clock"/>
  <arg unless="$(arg clock)" name="clock_flag" value=""/>
  <arg if="$(arg wait_for_subscribers)" name="wait_flag" value="--wait-for-subscribers"/>
  <arg unless="$(arg wait_for_subscribers)" name="wait_flag" value=""/>
  <arg if="$(arg pause)" name="pause_flag" value="--pause"/>
  <arg unless="$(arg pause)" name="pause_flag" value=""/>
  <node pkg="rosbag" type="play" name="player" output="screen"
        args="--quiet --rate=$(arg rate) --delay=$(arg delay) $(arg loop_flag) $(arg clock_flag) $(arg wait_flag) $(arg pause_flag) $(arg bag)"/>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find embedded_stereo)/config/stereo.rviz -f $(arg fixed_frame)"/>
</launch>
