<!-- Shared by the synthetic_*.test files: writes the bag of a synthetic scenario, plays it
     through launch/playback.launch and runs pipeline_synthetic_test_node against its ground
     truth.

     Why it works under rostest, which starts every node at once:
     - the bag is written by make_synthetic_bag_node from a <param command="...">, which
       roslaunch runs while it reads this file, before any node starts, so the bag exists when
       rosbag play opens it (at a unique $(anon) path; the test node deletes it at the end);
     - the player starts paused (pause:=true); the test node resumes it through rosbag's
       /player/pause_playback service once the lazily-subscribing nodelet chain is connected
       end to end, so no frame is lost to start-up and the frame counts are exact;
     - the scene and the frame schedule are named (scenario, lead_good, bad_rounds, tail_good,
       rate_hz), so the test node renders the same ground truth the bag was made from. -->
<launch>
  <arg name="test_name"/>
  <arg name="scenario"/>
  <arg name="rectify_mode" default="none"/>
  <arg name="window_size" default="9"/>
  <arg name="min_disparity" default="0"/>
  <arg name="disparity_range" default="64"/>
  <!-- The matching cost and its aggregation ("" = the config's: SAD over the window). -->
  <arg name="cost" default=""/>
  <arg name="aggregation" default=""/>
  <!-- The FPGA backend's device setting ("" = none), given to whatever backend runs. -->
  <arg name="device" default=""/>
  <!-- Also run Debian's depth_image_proc point_cloud_xyz on depth/image_rect (in the depth/
       namespace: no remap, it finds depth/camera_info beside the image) and compare its
       cloud with points2. -->
  <arg name="depth_image_proc" default="false"/>
  <arg name="namespace" default="stereo"/>
  <arg name="manager" default="stereo_nodelet_manager"/>
  <arg name="rate_hz" default="10"/>
  <arg name="lead_good" default="8"/>
  <arg name="bad_rounds" default="2"/>
  <arg name="tail_good" default="12"/>
  <arg name="bag" default="/tmp/$(anon embedded_stereo_synthetic).bag"/>

  <param name="$(arg test_name)_bag" command="rosrun embedded_stereo make_synthetic_bag_node
      --scenario $(arg scenario) --output $(arg bag) --namespace /$(arg namespace)
      --rate $(arg rate_hz) --lead $(arg lead_good) --rounds $(arg bad_rounds)
      --tail $(arg tail_good)"/>

  <include file="$(find embedded_stereo)/launch/playback.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="pause" value="true"/>
    <arg name="delay" value="0.2"/>
    <arg name="namespace" value="$(arg namespace)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="rectify_mode" value="$(arg rectify_mode)"/>
    <arg name="window_size" value="$(arg window_size)"/>
    <arg name="min_disparity" value="$(arg min_disparity)"/>
    <arg name="disparity_range" value="$(arg disparity_range)"/>
    <arg name="cost" value="$(arg cost)"/>
    <arg name="aggregation" value="$(arg aggregation)"/>
    <arg name="device" value="$(arg device)"/>
  </include>

  <node if="$(arg depth_image_proc)" ns="$(arg namespace)/depth" pkg="nodelet" type="nodelet"
        name="point_cloud_xyz" args="standalone depth_image_proc/point_cloud_xyz"/>

  <test test-name="$(arg test_name)" pkg="embedded_stereo" type="pipeline_synthetic_test_node"
        time-limit="120">
    <param name="scenario" value="$(arg scenario)"/>
    <param name="namespace" value="/$(arg namespace)"/>
    <param name="bag" value="$(arg bag)"/>
    <param name="player_service" value="/player/pause_playback"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="lead_good" value="$(arg lead_good)"/>
    <param name="bad_rounds" value="$(arg bad_rounds)"/>
    <param name="tail_good" value="$(arg tail_good)"/>
    <param name="window_size" value="$(arg window_size)"/>
    <param name="min_disparity" value="$(arg min_disparity)"/>
    <param name="disparity_range" value="$(arg disparity_range)"/>
    <!-- What the disparity nodelet's dynamic_reconfigure server must hold: each arg, or
         config/default.yaml's value (SAD over the window) where it is "". -->
    <param name="expected_cost" value="$(eval arg('cost') or 'sad')"/>
    <param name="expected_aggregation" value="$(eval arg('aggregation') or 'window')"/>
    <param if="$(arg depth_image_proc)" name="depth_image_proc_points" value="/$(arg namespace)/depth/points"/>
    <!-- Thresholds: disparity density and accuracy on the evaluation mask (the scene is
         noise-free: about 0.998 and 0.9999 are measured), frames received (of the good ones
         sent) and the lowest acceptable output rate (7.5 Hz expected: 30 of 40 frames at
         10 Hz are good). -->
    <param name="min_density" value="0.95"/>
    <param name="min_within_one_pixel" value="0.98"/>
    <param name="min_received_fraction" value="0.9"/>
    <param name="min_rate_hz" value="4.0"/>
    <rosparam param="required_nodes" subst_value="true">
      [/$(arg namespace)/$(arg manager), /$(arg namespace)/rectify, /$(arg namespace)/disparity,
       /$(arg namespace)/confidence_filter, /$(arg namespace)/point_cloud]
    </rosparam>
  </test>
</launch>
