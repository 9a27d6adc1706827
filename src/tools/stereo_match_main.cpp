// stereo_match: SAD stereo matching of an image pair from files (see stereoMatchUsage()).
#include "embedded_stereo/tools/stereo_match.h"

int main(int argc, char** argv) { return embedded_stereo::tools::runStereoMatch(argc, argv); }
