<!-- Shared by capture_pipeline.test and capture_video.test: launch/stereo.launch (the
     capture nodelet and the whole pipeline in one manager) with the `files` source (an image
     sequence or a side-by-side video; rectify_mode none: the Aloe pair is rectified), and
     capture_pipeline_test_node checking what comes out.

     The data (pairs of Debian's Aloe pair, a side-by-side AVI, calibration YAMLs) is written
     by capture_pipeline_test_node prepare mode from a <param command="...">, which roslaunch runs
     while it reads this file, before any node starts, so camera_info_manager finds the YAMLs
     at its URLs; the test node removes the folder at the end. -->
<launch>
  <arg name="test_name"/>
  <arg name="mode"/>  <!-- sequence or video -->
  <arg name="set_camera_info" default="false"/>
  <arg name="pairs" default="4"/>
  <arg name="check_pairs" default="5"/>
  <arg name="rate" default="2"/>
  <arg name="loop" default="true"/>
  <arg name="dir" default="/tmp/$(anon embedded_stereo_capture)"/>

  <param name="$(arg test_name)_data" command="rosrun embedded_stereo capture_pipeline_test_node --prepare $(arg dir) $(arg pairs)"/>

  <!-- The robot's launch file, with the files source (rectify_mode none: Aloe is rectified). -->
  <arg if="$(eval arg('mode') == 'sequence')" name="left_pattern" value="$(arg dir)/left%04d.png"/>
  <arg unless="$(eval arg('mode') == 'sequence')" name="left_pattern" value=""/>
  <arg if="$(eval arg('mode') == 'sequence')" name="right_pattern" value="$(arg dir)/right*.png"/>
  <arg unless="$(eval arg('mode') == 'sequence')" name="right_pattern" value=""/>
  <arg if="$(eval arg('mode') == 'video')" name="video" value="$(arg dir)/sbs.avi"/>
  <arg unless="$(eval arg('mode') == 'video')" name="video" value=""/>
  <include file="$(find embedded_stereo)/launch/stereo.launch">
    <arg name="source" value="files"/>
    <arg name="left_pattern" value="$(arg left_pattern)"/>
    <arg name="right_pattern" value="$(arg right_pattern)"/>
    <arg name="video" value="$(arg video)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="loop" value="$(arg loop)"/>
    <arg name="left_camera_info_url" value="file://$(arg dir)/left.yaml"/>
    <arg name="right_camera_info_url" value="file://$(arg dir)/right.yaml"/>
    <arg name="rectify_mode" value="none"/>
  </include>

  <!-- The cases of this mode only (set_camera_info: the case storing a calibration too). -->
  <arg if="$(arg set_camera_info)" name="cases"
       value="CapturePipeline.EveryPairThroughThePipelineWithTheCaptureStamp:CapturePipeline.SetCameraInfoStoresTheCalibration"/>
  <arg if="$(eval not set_camera_info and loop)" name="cases"
       value="CapturePipeline.EveryPairThroughThePipelineWithTheCaptureStamp"/>
  <arg if="$(eval not set_camera_info and not loop)" name="cases"
       value="CapturePipeline.EveryPairExactlyOnceWithLoopOff"/>
  <test test-name="$(arg test_name)" pkg="embedded_stereo" type="capture_pipeline_test_node" time-limit="180"
        args="--gtest_filter=$(arg cases)">
    <param name="namespace" value="/stereo"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="dir" value="$(arg dir)"/>
    <param name="pairs" value="$(arg pairs)"/>
    <param name="check_pairs" value="$(arg check_pairs)"/>
    <param name="set_camera_info" value="$(arg set_camera_info)"/>
    <param name="loop_off" value="$(eval not loop)"/>
  </test>
</launch>
