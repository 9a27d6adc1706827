<!-- Depth from the FPGA's own cameras (the M6 wires both to the FPGA), matched on the device
     where the camera interfaces wrote them: the fpga_stereo nodelet stands for capture,
     rectify, disparity and confidence_filter (nothing uploaded over the CPU bus, the checks done
     on the device, one result word a pixel back), then point_cloud and the rig in tf2 as in
     pipeline.launch, in one nodelet manager. In namespace $(arg namespace): disparity,
     left|right/camera_info, left|right/image_rect and left/image_rect_color (read out of the
     device only while subscribed: rviz, the cloud's colour), points2, depth/image_rect.
       roslaunch embedded_stereo fpga_stereo.launch fpga_device:=uio:/dev/uio0 width:=352 height:=288 \
           left_camera_info_url:=file:///path/left.yaml right_camera_info_url:=file:///path/right.yaml
       roslaunch embedded_stereo fpga_stereo.launch emulator:=true fpga_device:=shm:stereo \
           emulator_args:="camera-left GLOB ..." (see rosrun embedded_stereo fpga_emulator -h)
     The cameras must need no rectification (the device has none): calibrations of an aligned
     rig, as rectify mode none takes them. The matching and confidence parameters come from
     `config`; only the checks the device runs are taken (left-right, uniqueness, cost
     thresholds); a config with other checks is refused with the reason. Both sets can be changed
     at run time with dynamic_reconfigure (fpga_stereo/matching, fpga_stereo/confidence). -->
<launch>
  <arg name="namespace" default="stereo"/>
  <arg name="manager" default="stereo_nodelet_manager"/>
  <arg name="manager_output" default="screen"/>
  <arg name="config" default="$(find embedded_stereo)/config/default.yaml"/>
  <!-- the device: uio:/dev/uioN (a board), shm:NAME (fpga_emulator), model (in-process) -->
  <arg name="fpga_device" default="model"/>
  <arg name="width" default="640"/>
  <arg name="height" default="480"/>
  <arg name="device_timeout" default="1.0"/>
  <arg name="verify_pixels" default="256"/>
  <arg name="retry_period" default="1.0"/>
  <!-- emulator:=true starts fpga_emulator serving fpga_device (shm:NAME), with emulator_args:
       its camera options (camera-left, camera-right, camera-rate; each with two dashes). -->
  <arg name="emulator" default="false"/>
  <arg name="emulator_args" default=""/>
  <arg name="left_frame_id" default="left_camera_optical_frame"/>
  <arg name="right_frame_id" default="right_camera_optical_frame"/>
  <arg name="left_camera_info_url" default=""/>
  <arg name="right_camera_info_url" default=""/>
  <arg name="depth_encoding" default=""/>
  <arg name="target_frame" default=""/>
  <arg name="publish_rig" default="true"/>
  <arg name="rig_frame" default="stereo_rig"/>
  <arg name="rig_parent_frame" default=""/>
  <arg name="rig_x" default="0"/>
  <arg name="rig_y" default="0"/>
  <arg name="rig_z" default="0"/>
  <arg name="rig_roll" default="0"/>
  <arg name="rig_pitch" default="0"/>
  <arg name="rig_yaw" default="0"/>

  <group ns="$(arg namespace)">
    <node pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="$(arg manager_output)"/>

    <node if="$(arg emulator)" pkg="embedded_stereo" type="fpga_emulator" name="fpga_emulator"
          args="--device $(arg fpga_device) $(arg emulator_args)" respawn="true" respawn_delay="1"
          output="$(arg manager_output)"/>

    <node pkg="nodelet" type="nodelet" name="fpga_stereo"
          args="load embedded_stereo/fpga_stereo $(arg manager)">
      <!-- the matching and confidence parameters, each with its dynamic_reconfigure server -->
      <rosparam command="load" file="$(arg config)" ns="matching"/>
      <rosparam command="load" file="$(arg config)" ns="confidence"/>
      <param name="fpga_device" value="$(arg fpga_device)"/>
      <param name="width" value="$(arg width)"/>
      <param name="height" value="$(arg height)"/>
      <param name="device_timeout" value="$(arg device_timeout)"/>
      <param name="verify_pixels" value="$(arg verify_pixels)"/>
      <param name="retry_period" value="$(arg retry_period)"/>
      <param name="left_frame_id" value="$(arg left_frame_id)"/>
      <param name="right_frame_id" value="$(arg right_frame_id)"/>
      <param name="left_camera_info_url" value="$(arg left_camera_info_url)"/>
      <param name="right_camera_info_url" value="$(arg right_camera_info_url)"/>
    </node>

    <node pkg="nodelet" type="nodelet" name="point_cloud"
          args="load embedded_stereo/point_cloud $(arg manager)">
      <param if="$(eval arg('target_frame') != '')" name="target_frame" value="$(arg target_frame)"/>
      <param if="$(eval arg('depth_encoding') != '')" name="depth_encoding" value="$(arg depth_encoding)"/>
    </node>

    <node if="$(arg publish_rig)" pkg="nodelet" type="nodelet" name="stereo_rig"
          args="load embedded_stereo/stereo_rig $(arg manager)">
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
