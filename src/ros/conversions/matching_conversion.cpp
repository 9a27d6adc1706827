#include "embedded_stereo/ros/matching_conversion.h"

#include "embedded_stereo/core/disparity.h"
#include "embedded_stereo/ros/image_conversion.h"

namespace embedded_stereo {
namespace {

// One evidence plane of the message: where it is, its encoding and OpenCV type.
struct PlaneLayout {
  const char* name;
  sensor_msgs::Image Matching::*message_plane;
  cv::Mat MatchingEvidence::*evidence_plane;
  const char* encoding;
  int cv_type;
  bool EvidenceRequest::*requested;  // the switch of an optional plane; null: mandatory
  bool optional() const { return requested != nullptr; }
};

const PlaneLayout kPlanes[] = {
    {"disparity", &Matching::disparity, &MatchingEvidence::disparity, "16SC1", CV_16SC1, nullptr},
    {"best_disparity", &Matching::best_disparity, &MatchingEvidence::best_disparity, "16SC1",
     CV_16SC1, nullptr},
    {"best_cost", &Matching::best_cost, &MatchingEvidence::best_cost, "32SC1", CV_32SC1, nullptr},
    {"second_disparity", &Matching::second_disparity, &MatchingEvidence::second_disparity,
     "16SC1", CV_16SC1, nullptr},
    {"second_cost", &Matching::second_cost, &MatchingEvidence::second_cost, "32SC1", CV_32SC1,
     nullptr},
    {"right_disparity", &Matching::right_disparity, &MatchingEvidence::right_disparity, "16SC1",
     CV_16SC1, nullptr},
    {"small_window_disparity", &Matching::small_window_disparity,
     &MatchingEvidence::small_window_disparity, "16SC1", CV_16SC1,
     &EvidenceRequest::small_window},
    {"texture", &Matching::texture, &MatchingEvidence::texture, "32FC1", CV_32FC1, &EvidenceRequest::texture},
};

// Whether `mat` is exactly the pixels of `image` (a view matchIntoMessage made).
bool viewsImage(const cv::Mat& mat, int cv_type, const sensor_msgs::Image& image) {
  return !mat.empty() && mat.type() == cv_type && mat.data == image.data.data() &&
         static_cast<uint32_t>(mat.rows) == image.height && static_cast<uint32_t>(mat.cols) == image.width &&
         mat.step[0] == image.step;
}

}  // namespace

void matchIntoMessage(int rows, int cols, const EvidenceRequest& request, Matching* message,
                      MatchingEvidence* evidence) {
  for (const PlaneLayout& plane : kPlanes) {
    const bool sized = !plane.optional() || request.*(plane.requested);
    evidence->*(plane.evidence_plane) =
        imageMessageView(sized ? rows : 0, sized ? cols : 0, plane.cv_type, plane.encoding, message->header,
                         &(message->*(plane.message_plane)));
  }
}

void toMatchingMessage(const MatchingEvidence& evidence, const std_msgs::Header& header,
                       const sensor_msgs::CameraInfo& left_info,
                       const sensor_msgs::CameraInfo& right_info, float compute_time_ms,
                       Matching* message) {
  message->header = header;
  for (const PlaneLayout& plane : kPlanes) {
    const cv::Mat& mat = evidence.*(plane.evidence_plane);
    sensor_msgs::Image& image = message->*(plane.message_plane);
    if (viewsImage(mat, plane.cv_type, image)) {
      image.header = header;
      image.encoding = plane.encoding;
    } else {
      toImageMessage(mat, plane.encoding, header, &image);
    }
  }
  message->subpixel_scale = kSubpixelScale;
  message->min_disparity = evidence.min_disparity;
  message->disparity_range = evidence.disparity_range;
  message->window_size = evidence.window_size;
  message->subpixel = evidence.subpixel;
  message->left_info = left_info;
  message->right_info = right_info;
  message->backend = evidence.backend;
  message->compute_time_ms = compute_time_ms;
}

Status viewMatchingMessage(const Matching& message, MatchingEvidence* evidence) {
  if (message.subpixel_scale != kSubpixelScale) {
    return Status::Error("matching has subpixel_scale " + std::to_string(message.subpixel_scale) +
                         ", expected " + std::to_string(kSubpixelScale));
  }
  if (message.window_size < 1 || message.window_size % 2 == 0) {
    return Status::Error("matching has window_size " + std::to_string(message.window_size) +
                         ", expected an odd size >= 1");
  }
  if (message.disparity_range < 1) {
    return Status::Error("matching has disparity_range " +
                         std::to_string(message.disparity_range) + ", expected >= 1");
  }
  cv::Mat views[sizeof(kPlanes) / sizeof(kPlanes[0])];
  int index = 0;
  for (const PlaneLayout& plane : kPlanes) {
    cv::Mat& view = views[index++];
    Status status = viewImageAs(message.*(plane.message_plane), plane.encoding, plane.cv_type,
                                plane.optional(), std::string("matching.") + plane.name, &view);
    if (!status) return status;
    if (!view.empty() && view.size() != views[0].size()) {
      return Status::Error(std::string("matching.") + plane.name + " is " +
                           std::to_string(view.cols) + "x" + std::to_string(view.rows) +
                           " but matching.disparity is " + std::to_string(views[0].cols) + "x" +
                           std::to_string(views[0].rows));
    }
  }
  index = 0;
  for (const PlaneLayout& plane : kPlanes) evidence->*(plane.evidence_plane) = views[index++];
  evidence->min_disparity = message.min_disparity;
  evidence->disparity_range = message.disparity_range;
  evidence->window_size = message.window_size;
  evidence->subpixel = message.subpixel;
  evidence->backend = message.backend;
  return Status::Ok();
}

}  // namespace embedded_stereo
