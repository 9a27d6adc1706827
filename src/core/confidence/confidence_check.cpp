#include "embedded_stereo/core/confidence/confidence_check.h"

#include <sstream>

#include "embedded_stereo/core/confidence/confidence_checks.h"

namespace embedded_stereo {

std::vector<std::unique_ptr<ConfidenceCheck>> makeConfidenceChecks(const ConfidenceOptions& o) {
  std::vector<std::unique_ptr<ConfidenceCheck>> checks;
  if (o.cost_threshold_check) {
    checks.push_back(std::make_unique<CostThresholdCheck>(o.cost_low, o.cost_high));
  }
  if (o.texture_check) checks.push_back(std::make_unique<TextureCheck>(o.texture_threshold));
  if (o.uniqueness_check) checks.push_back(std::make_unique<UniquenessCheck>(o.uniqueness_ratio));
  if (o.second_best_check) {
    checks.push_back(std::make_unique<SecondBestCheck>(o.second_best_max_distance));
  }
  if (o.multi_window_check) {
    checks.push_back(std::make_unique<MultiWindowCheck>(o.multi_window_max_diff));
  }
  if (o.left_right_check) checks.push_back(std::make_unique<LeftRightCheck>(o.left_right_max_diff));
  return checks;
}

Status checkEvidencePlane(const cv::Mat& plane, const char* plane_name, cv::Size size, int type,
                          const char* check) {
  std::ostringstream why;
  if (plane.empty()) {
    why << "the " << check << " check needs the evidence plane " << plane_name
        << ", which is empty";
    if (std::string(plane_name) == "small_window_disparity" ||
        std::string(plane_name) == "texture") {
      why << " (configure the backend with ConfidenceFilter::evidenceRequest())";
    }
  } else if (plane.size() != size) {
    why << "evidence plane " << plane_name << " is " << plane.cols << "x" << plane.rows
        << " but best_disparity is " << size.width << "x" << size.height;
  } else if (plane.type() != type) {
    why << "evidence plane " << plane_name << " has OpenCV type " << plane.type()
        << ", expected " << type;
  }
  const std::string message = why.str();
  return message.empty() ? Status::Ok() : Status::Error(message);
}

}  // namespace embedded_stereo
