#include "embedded_stereo/capture/stereo_source_factory.h"

#include "embedded_stereo/capture/fpga_source.h"
#include "embedded_stereo/capture/image_sequence_source.h"
#include "embedded_stereo/capture/side_by_side_device_source.h"
#include "embedded_stereo/capture/side_by_side_video_source.h"
#include "embedded_stereo/capture/v4l2_stereo_source.h"

namespace embedded_stereo {

Status makeStereoSource(const StereoSourceOptions& options, std::unique_ptr<StereoSource>* source) {
  source->reset();
  Status status = validateStereoSourceOptions(options);
  if (!status) return status;
  if (options.source == "fpga") return makeFpgaStereoSource(options, source);
  if (options.source == "v4l2") {
    source->reset(new V4l2StereoSource(options));
  } else if (options.source == "side_by_side") {
    source->reset(new SideBySideDeviceSource(options));
  } else if (!options.video.empty()) {
    source->reset(new SideBySideVideoSource(options));
  } else {
    source->reset(new ImageSequenceSource(options));
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
