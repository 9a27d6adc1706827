// estimate_affine: the affine correction of a stereo rig from image pairs (see estimateAffineUsage()).
#include "embedded_stereo/tools/estimate_affine.h"

int main(int argc, char** argv) { return embedded_stereo::tools::runEstimateAffine(argc, argv); }
