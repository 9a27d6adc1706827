<!-- Debian's stereo_image_proc chain (image_proc for each camera, disparity, point_cloud2, all at
     their defaults) in namespace stereo, loaded into a nodelet manager started elsewhere: the
     comparison of benchmark/pipeline_benchmark.sh (ros-stereo-image-proc and
     libstereo-image-proc-dev, benchmark dependencies only). -->
<launch>
  <arg name="manager"/>  <!-- globally qualified -->
  <group ns="stereo">
    <include file="$(find stereo_image_proc)/launch/stereo_image_proc.launch">
      <arg name="manager" value="$(arg manager)"/>
    </include>
  </group>
</launch>
