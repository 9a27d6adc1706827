// Registers the FPGA backend with pluginlib as "embedded_stereo/fpga" (see backend_plugins.xml).
#include <pluginlib/class_list_macros.hpp>

#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/backends/stereo_backend.h"

PLUGINLIB_EXPORT_CLASS(embedded_stereo::FpgaBackend, embedded_stereo::StereoBackend)
