#!/usr/bin/env bash
# Installs every Debian 12 package that embedded_stereo needs to build, test and run the demo
# (ROS 1 as Debian packages it, OpenCV, Eigen, yaml-cpp, GoogleTest, Verilator and yosys for the
# RTL core, the Aloe data in opencv-doc).
# Packages already installed are skipped; nothing is done when all are there.
#   scripts/install_deps.sh            # build, test and demo
set -euo pipefail
export PATH=/usr/bin:$PATH
export DEBIAN_FRONTEND=noninteractive

PACKAGES=(
  build-essential cmake
  # ROS 1 (Debian's packages): catkin, roscpp, roslaunch, rostest, rosbag, nodelet, pluginlib
  ros-base-dev catkin python3-catkin-pkg python3-rospkg rosbash rosout
  python3-roslaunch python3-rostest librostest-dev python3-rostopic python3-rosbag librosbag-dev
  libnodeletlib-dev libnodeletlib-tools pluginlib-dev
  # image pipeline pieces
  libimage-transport-dev libcv-bridge-dev python3-cv-bridge libimage-geometry-dev
  libcamera-info-manager-dev libtf2-ros-dev libtf2-sensor-msgs-dev libtf2-eigen-dev
  libgeometry-msgs-dev libstereo-msgs-dev
  libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  libdiagnostic-updater-dev
  # libraries and tests
  libopencv-dev python3-opencv libeigen3-dev libyaml-cpp-dev python3-yaml
  libgtest-dev google-mock libbenchmark-dev libstd-srvs-dev
  # objdump, for the SIMD isolation test (build-essential brings it too)
  binutils
  # the RTL SAD core: Verilator (co-simulation, built into the FPGA backend), yosys (hw/synth.sh),
  # nextpnr-ice40 (hw/pnr.sh: place and route on an iCE40, a measured Fmax)
  verilator yosys nextpnr-ice40
  # demo: the Aloe pair, plots, a virtual display for screenshots
  opencv-doc python3-matplotlib python3-numpy xvfb
  # tests: depth_image_proc's point_cloud_xyz on our depth (synthetic_verged rostest); rviz
  # under Xvfb with imagemagick's import and xwininfo (test/rviz/rviz_cloud_check.sh)
  libdepth-image-proc-dev rviz imagemagick x11-utils
  # benchmark/pipeline_benchmark.sh: Debian's stereo_image_proc, what the pipeline is held against
  # (the node, and the -dev package for its nodelet plugins and launch file)
  ros-stereo-image-proc libstereo-image-proc-dev
)

missing=()
for package in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install_deps: all ${#PACKAGES[@]} packages are installed"
  exit 0
fi

SUDO=()
if [[ "$(id -u)" -ne 0 ]]; then
  if command -v sudo >/dev/null; then
    SUDO=(sudo -E)
  else
    echo "install_deps: missing packages and not root (no sudo): ${missing[*]}" >&2
    exit 1
  fi
fi
echo "install_deps: installing ${missing[*]}"
"${SUDO[@]}" apt-get update -q
"${SUDO[@]}" apt-get install -y -q "${missing[@]}" </dev/null
