// StereoSource is an interface (include/embedded_stereo/capture/stereo_source.h); the sources
// live beside this file, one per kind.
#include "embedded_stereo/capture/stereo_source.h"
