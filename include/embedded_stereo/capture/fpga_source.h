// Frames from the FPGA's camera interfaces through the FPGA backend's device link (the M6
// wires both cameras to the FPGA, thesis 2.6): grey pairs of width x height that the device
// wrote into its SRAM frame buffers, read out by the camera driver
// (src/backends/fpga/fpga_camera.h) with the device's first-pixel stamps of each view (its
// 50 MHz cycle counter mapped to wall time at the first pair), so the skew between the
// cameras is measured on the device clock. Pairs beyond max_skew are dropped and counted;
// rate > 0 keeps pairs at most that often (by their stamps) from cameras that run faster.
#pragma once

#include <memory>

#include "embedded_stereo/capture/stereo_source.h"
#include "embedded_stereo/capture/stereo_source_options.h"

namespace embedded_stereo {

// Creates the FPGA source for options.fpga_device ("shm:NAME", "uio:/dev/uioN", "model"),
// with options.width, height (the cameras' frame size, within the interfaces' limits),
// rate (0: every pair) and max_skew (seconds, > 0). Not opened yet: open() probes the device.
Status makeFpgaStereoSource(const StereoSourceOptions& options, std::unique_ptr<StereoSource>* source);

}  // namespace embedded_stereo
