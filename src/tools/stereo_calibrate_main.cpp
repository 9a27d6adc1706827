// stereo_calibrate: chessboard pairs -> camera_calibration YAMLs (see stereoCalibrateUsage()).
#include "embedded_stereo/tools/stereo_calibrate.h"

int main(int argc, char** argv) { return embedded_stereo::tools::runStereoCalibrate(argc, argv); }
