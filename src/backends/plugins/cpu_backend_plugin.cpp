// Registers the CPU backend with pluginlib as "embedded_stereo/cpu" (see backend_plugins.xml).
#include <pluginlib/class_list_macros.hpp>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/stereo_backend.h"

PLUGINLIB_EXPORT_CLASS(embedded_stereo::CpuBackend, embedded_stereo::StereoBackend)
