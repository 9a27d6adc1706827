<!-- One extra embedded_stereo/confidence_filter nodelet for confidence_fill.test, loaded into
     the pipeline's manager in namespace $(arg fill_namespace)/$(arg mode) (topics disparity,
     confidence, statistics there), fed by the pipeline's matching topic. Parameters: the
     package defaults (config/default.yaml, as the pipeline's own filter) with `fill` set. -->
<launch>
  <arg name="mode"/>
  <arg name="fill"/>
  <arg name="fill_namespace"/>
  <arg name="manager"/>
  <arg name="matching"/>
  <group ns="$(arg fill_namespace)/$(arg mode)">
    <node pkg="nodelet" type="nodelet" name="confidence_filter"
          args="load embedded_stereo/confidence_filter $(arg manager)">
      <remap from="matching" to="$(arg matching)"/>
      <rosparam command="load" file="$(find embedded_stereo)/config/default.yaml"/>
      <param name="fill" value="$(arg fill)"/>
    </node>
  </group>
</launch>
