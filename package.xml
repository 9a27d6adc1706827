<?xml version="1.0"?>
<package format="2">
  <name>embedded_stereo</name>
  <version>0.1.0</version>
  <description>
    Stereo depth for robots: rectification, SAD block matching on the CPU or an FPGA device,
    confidence filtering, disparity, REP 118 depth images and PointCloud2. Topic-compatible
    with stereo_image_proc.
  </description>
  <maintainer email="maintainers@embedded-stereo.org">embedded_stereo maintainers</maintainer>
  <license>BSD</license>

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>stereo_msgs</depend>
  <depend>std_msgs</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>image_geometry</depend>
  <depend>message_filters</depend>
  <depend>dynamic_reconfigure</depend>
  <depend>diagnostic_updater</depend>
  <depend>rosbag</depend>
  <depend>camera_info_manager</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_sensor_msgs</depend>
  <depend>tf2_geometry_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>libopencv-dev</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>

  <build_depend>message_generation</build_depend>
  <!-- hw/generate_interface.py: the FPGA interface from hw/registers.yaml -->
  <build_depend>python3-yaml</build_depend>
  <!-- the RTL core (hw/rtl): Verilated into the FPGA backend at build time; yosys for hw/synth.sh,
       nextpnr-ice40 for hw/pnr.sh -->
  <build_depend>verilator</build_depend>
  <test_depend>yosys</test_depend>
  <test_depend>nextpnr-ice40</test_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-numpy</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>std_srvs</test_depend>
  <test_depend>gtest</test_depend>
  <!-- the synthetic_verged rostest runs depth_image_proc's point_cloud_xyz on depth/image_rect -->
  <test_depend>depth_image_proc</test_depend>
  <!-- test/rviz/rviz_cloud_check.sh: rviz under Xvfb, screenshots with imagemagick's import -->
  <test_depend>rviz</test_depend>
  <test_depend>xvfb</test_depend>
  <test_depend>imagemagick</test_depend>
  <test_depend>x11-utils</test_depend>
  <!-- objdump: test/core/simd/kernel_isolation_test.cpp -->
  <test_depend>binutils</test_depend>
  <!-- benchmark/pipeline_benchmark.sh compares the pipeline with stereo_image_proc (a benchmark
       dependency only: nothing at run time needs it) -->
  <test_depend>stereo_image_proc</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
    <embedded_stereo plugin="${prefix}/backend_plugins.xml"/>
  </export>
</package>
