// evaluate: disparity quality against ground truth (see evaluateUsage()).
#include "embedded_stereo/tools/evaluate.h"

int main(int argc, char** argv) { return embedded_stereo::tools::runEvaluate(argc, argv); }
