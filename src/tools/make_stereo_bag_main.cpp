// make_stereo_bag: writes a stereo rosbag from image pairs (see makeStereoBagUsage()).
#include "embedded_stereo/tools/make_stereo_bag.h"

int main(int argc, char** argv) { return embedded_stereo::tools::runMakeStereoBag(argc, argv); }
