// Makes the stereo source that StereoSourceOptions::source names.
#pragma once

#include <memory>

#include "embedded_stereo/capture/stereo_source.h"
#include "embedded_stereo/capture/stereo_source_options.h"

namespace embedded_stereo {

// Validates `options` and creates the source (not opened yet: call open()). An error naming
// the problem for invalid options or an unknown source kind.
Status makeStereoSource(const StereoSourceOptions& options, std::unique_ptr<StereoSource>* source);

}  // namespace embedded_stereo
