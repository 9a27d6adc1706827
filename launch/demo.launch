<!-- Headless demo on a recorded stereo bag (scripts/run_demo makes one from the Middlebury Aloe
     pair): plays it through the pipeline and records the outputs with record_outputs, which
     writes disparity.png, depth.png, points.ply, summary.json and summary.txt into
     `output_dir` and then ends the launch as Ctrl-C would (summary.json says whether every
     output arrived).
       roslaunch embedded_stereo demo.launch bag:=output/demo/aloe.bag output_dir:=$PWD/output/demo -->
<launch>
  <arg name="bag"/>
  <arg name="output_dir"/>
  <!-- Ground-truth disparity of the left view (PNG, pixels x gt_scale, 0 = unknown); "" = none. -->
  <arg name="ground_truth" default=""/>
  <arg name="gt_scale" default="1"/>
  <arg name="frames" default="10"/>
  <arg name="timeout" default="240"/>
  <arg name="namespace" default="stereo"/>
  <arg name="config" default="$(find embedded_stereo)/config/aloe.yaml"/>
  <arg name="rectify_mode" default="none"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="false"/>

  <include file="$(find embedded_stereo)/launch/playback.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="namespace" value="$(arg namespace)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="rectify_mode" value="$(arg rectify_mode)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <!-- The pipeline subscribes lazily: play only once the recorder's subscriptions reach
         the bag's topics, so that no frame is lost. -->
    <arg name="wait_for_subscribers" value="true"/>
  </include>

  <arg if="$(eval arg('ground_truth') != '')" name="gt_flags"
       value="--ground-truth $(arg ground_truth) --gt-scale $(arg gt_scale)"/>
  <arg unless="$(eval arg('ground_truth') != '')" name="gt_flags" value=""/>
  <node pkg="embedded_stereo" type="record_outputs" name="record_outputs" ns="$(arg namespace)"
        output="screen"
        args="--output-dir $(arg output_dir) --frames $(arg frames) --timeout $(arg timeout) --end-launch true $(arg gt_flags)"/>
</launch>
