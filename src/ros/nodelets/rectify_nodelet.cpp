// embedded_stereo/rectify: left|right/image_raw (+ camera_info) -> left|right/image_rect (mono8)
// and left|right/image_rect_color. Mode `none`: already rectified input passed through without
// copying; mode `calibrated`: undistort and rectify from the camera_info (as image_proc);
// mode `affine` (thesis 4.5.1): the left image passed through, the right one turned and
// shifted by an AffineCorrection (YAML `affine_file`, dynamic_reconfigure at run time), with
// left|right/camera_info_rect consistent with it (pipeline.launch remaps the later stages to
// them) and the service `~estimate_affine` that self-calibrates the correction from recent
// raw pairs; `monitor_period` > 0 re-estimates it periodically and warns when the rig moved.
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <dynamic_reconfigure/server.h>
#include <image_geometry/pinhole_camera_model.h>
#include <boost/bind/bind.hpp>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <opencv2/imgproc.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include "embedded_stereo/EstimateAffine.h"
#include "embedded_stereo/RectifyConfig.h"
#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "embedded_stereo/core/rectification/affine_rectifier.h"
#include "embedded_stereo/ros/affine_camera_info.h"
#include "embedded_stereo/ros/image_conversion.h"
#include "embedded_stereo/ros/message_pool.h"
#include "embedded_stereo/ros/stereo_geometry.h"
#include "config_guard.h"
#include "max_image_pixels.h"
#include "nodelet_diagnostics.h"
#include "recent_pairs.h"

namespace embedded_stereo {

using namespace boost::placeholders;  // _1, _2, ... of boost::bind

using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::Image;
using sensor_msgs::ImageConstPtr;

class RectifyNodelet : public nodelet::Nodelet {
 private:
  enum class Mode { kNone, kCalibrated, kAffine };
  // One camera: its subscriptions, publishers and camera model.
  struct Camera {
    std::string side;  // "left" or "right"
    image_transport::Subscriber image_sub;         // mode none
    image_transport::CameraSubscriber camera_sub;  // modes calibrated and affine
    image_transport::Publisher rect_pub, colour_pub;
    ros::Publisher info_rect_pub;                  // mode affine: camera_info_rect
    image_geometry::PinholeCameraModel model;
    cv::Mat estimation_grey;  // grey view offered to the recent pairs (mode affine)
    // The messages this side publishes, written in place (see MessagePool).
    MessagePool<Image> rectified_pool, mono_pool;
  };

 public:
  ~RectifyNodelet() override;

 private:
  void onInit() override;
  void connectCb();
  void passThrough(Camera& camera, const ImageConstPtr& image);
  void rectify(Camera& camera, const ImageConstPtr& image, const CameraInfoConstPtr& info);
  void affineRectify(Camera& camera, const ImageConstPtr& image, const CameraInfoConstPtr& info);
  // Publishes `colour` (any accepted encoding) on image_rect_color and its mono8 on image_rect.
  Status publish(Camera& camera, const ImageConstPtr& colour);
  void reject(const Camera& camera, const std::string& reason);

  // Mode affine: parameters, self-calibration and monitoring.
  void initAffine(ros::NodeHandle& private_nh);
  void configCb(RectifyConfig& config, uint32_t level);
  bool estimateCb(EstimateAffine::Request& request, EstimateAffine::Response& response);
  Status estimate(AffineEstimate* estimate, int* pairs);
  void monitor();

  Mode mode_ = Mode::kNone;
  int interpolation_ = cv::INTER_LINEAR;
  int64_t max_image_pixels_ = kDefaultMaxImagePixels;
  std::unique_ptr<image_transport::ImageTransport> it_;
  std::array<Camera, 2> cameras_;
  std::mutex connect_mutex_;
  std::mutex process_mutex_;
  NodeletDiagnostics diagnostics_;

  // Mode affine. The correction is set by configCb() (under correction_mutex_) and taken up
  // by the next right frame (under process_mutex_), which reconfigures the rectifier.
  std::mutex correction_mutex_;
  AffineCorrection correction_;
  bool correction_valid_ = false;
  std::string correction_error_;
  uint64_t correction_version_ = 0, rectifier_version_ = ~uint64_t(0);
  AffineRectifier rectifier_;
  CameraInfoConstPtr left_info_;  // latest left camera_info (the right camera_info_rect needs it)
  boost::recursive_mutex config_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<RectifyConfig>> config_server_;
  ConfigGuard<RectifyConfig> config_guard_;
  ros::ServiceServer estimate_service_;
  RecentPairs recent_pairs_;
  AffineEstimationOptions estimation_options_;
  std::mutex estimation_mutex_;  // one estimate at a time
  double monitor_period_ = 0.0, monitor_roll_threshold_ = 0.2, monitor_shift_threshold_ = 1.0;
  std::atomic<bool> stopping_{false};
  std::thread monitor_thread_;
  std::string last_note_;
};

RectifyNodelet::~RectifyNodelet() {
  stopping_ = true;
  if (monitor_thread_.joinable()) monitor_thread_.join();
}

void RectifyNodelet::onInit() {
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& private_nh = getPrivateNodeHandle();
  it_.reset(new image_transport::ImageTransport(nh));
  std::string mode;
  private_nh.param("mode", mode, std::string("none"));
  private_nh.param("interpolation", interpolation_, static_cast<int>(cv::INTER_LINEAR));
  if (mode == "calibrated") {
    mode_ = Mode::kCalibrated;
  } else if (mode == "affine") {
    mode_ = Mode::kAffine;
  } else if (mode != "none") {
    NODELET_ERROR("parameter mode '%s' refused: use none, calibrated or affine; nothing will be published",
                  mode.c_str());
    return;
  }
  if (interpolation_ < cv::INTER_NEAREST || interpolation_ > cv::INTER_LANCZOS4) {
    NODELET_ERROR("parameter interpolation %d refused: use 0 (nearest) .. 4 (lanczos); using 1 (linear)",
                  interpolation_);
    interpolation_ = cv::INTER_LINEAR;
  }
  std::string error;
  max_image_pixels_ = readMaxImagePixels(private_nh, &error);
  if (!error.empty()) NODELET_ERROR("%s", error.c_str());
  diagnostics_.init(nh, private_nh, getName());
  cameras_[0].side = "left";
  cameras_[1].side = "right";
  if (mode_ == Mode::kAffine) initAffine(private_nh);
  image_transport::SubscriberStatusCallback connect_cb = boost::bind(&RectifyNodelet::connectCb, this);
  ros::SubscriberStatusCallback info_connect_cb = boost::bind(&RectifyNodelet::connectCb, this);
  std::lock_guard<std::mutex> lock(connect_mutex_);
  for (Camera& camera : cameras_) {
    camera.rect_pub = it_->advertise(camera.side + "/image_rect", 1, connect_cb, connect_cb);
    camera.colour_pub = it_->advertise(camera.side + "/image_rect_color", 1, connect_cb, connect_cb);
    if (mode_ == Mode::kAffine)
      camera.info_rect_pub = nh.advertise<sensor_msgs::CameraInfo>(camera.side + "/camera_info_rect", 1,
                                                                   info_connect_cb, info_connect_cb);
  }
}

void RectifyNodelet::initAffine(ros::NodeHandle& private_nh) {
  // The correction: the YAML file's values are the parameters' starting values (explicit
  // parameters roll_degrees, tx, ... override them), then dynamic_reconfigure owns them.
  std::string affine_file;
  private_nh.param("affine_file", affine_file, std::string());
  AffineCorrection from_file;
  if (!affine_file.empty()) {
    const Status status = readAffineCorrection(affine_file, &from_file);
    if (!status) {
      NODELET_ERROR("affine_file '%s' refused: %s; starting from no correction", affine_file.c_str(),
                    status.message().c_str());
      from_file = AffineCorrection();
    }
  }
  const std::pair<const char*, double> keys[] = {
      {"roll_degrees", from_file.roll_degrees}, {"tx", from_file.tx}, {"ty", from_file.ty},
      {"scale", from_file.scale}, {"centre_x", from_file.centre_x}, {"centre_y", from_file.centre_y}};
  for (const auto& key : keys)
    if (!private_nh.hasParam(key.first)) private_nh.setParam(key.first, key.second);

  int pairs = 5;
  private_nh.param("estimation_pairs", pairs, 5);
  double interval = 1.0;
  private_nh.param("estimation_interval", interval, 1.0);
  private_nh.param("estimation_features", estimation_options_.features, std::string("orb"));
  private_nh.param("estimation_fit_scale", estimation_options_.fit_scale, false);
  private_nh.param("monitor_period", monitor_period_, 0.0);
  private_nh.param("monitor_roll_threshold", monitor_roll_threshold_, 0.2);
  private_nh.param("monitor_shift_threshold", monitor_shift_threshold_, 1.0);
  if (pairs < 1 || pairs > 100) {
    NODELET_ERROR("estimation_pairs %d refused: use 1..100; using 5", pairs);
    pairs = 5;
  }
  if (!(interval >= 0.0)) {
    NODELET_ERROR("estimation_interval %g refused: must be >= 0; using 1", interval);
    interval = 1.0;
  }
  recent_pairs_.configure(pairs, interval);

  config_server_.reset(new dynamic_reconfigure::Server<RectifyConfig>(config_mutex_, private_nh));
  config_server_->setCallback(boost::bind(&RectifyNodelet::configCb, this, _1, _2));
  estimate_service_ = private_nh.advertiseService("estimate_affine", &RectifyNodelet::estimateCb, this);
  if (monitor_period_ > 0.0) monitor_thread_ = std::thread([this] { monitor(); });
}

void RectifyNodelet::configCb(RectifyConfig& config, uint32_t) {
  AffineCorrection correction;
  correction.roll_degrees = config.roll_degrees;
  correction.tx = config.tx;
  correction.ty = config.ty;
  correction.scale = config.scale;
  correction.centre_x = config.centre_x;
  correction.centre_y = config.centre_y;
  const Status status = checkAffineCorrection(correction, cv::Size());
  const std::string error = config_guard_.update(&config, status, "affine correction");
  std::lock_guard<std::mutex> lock(correction_mutex_);
  if (!error.empty()) {
    NODELET_ERROR("%s", error.c_str());
    if (!status) {
      if (!correction_valid_) correction_error_ = status.message();
      return;
    }
  }
  correction_ = correction;
  correction_valid_ = true;
  ++correction_version_;
}

Status RectifyNodelet::estimate(AffineEstimate* result, int* pairs) {
  std::lock_guard<std::mutex> lock(estimation_mutex_);
  const std::vector<AffineEstimationPair> recent = recent_pairs_.pairs();
  *pairs = static_cast<int>(recent.size());
  if (recent.empty())
    return Status::Error("no raw pairs seen yet: the estimate needs frames on left|right/image_raw "
                         "(someone must subscribe to the rectified images)");
  return estimateAffineCorrection(recent, estimation_options_, result);
}

bool RectifyNodelet::estimateCb(EstimateAffine::Request& request, EstimateAffine::Response& response) {
  AffineEstimate result;
  int pairs = 0;
  const Status status = estimate(&result, &pairs);
  response.pairs = pairs;
  if (!status) {
    response.success = false;
    response.message = "affine estimate failed: " + status.message();
    NODELET_ERROR("%s", response.message.c_str());
    return true;
  }
  const AffineCorrection& c = result.correction;
  response.roll_degrees = c.roll_degrees;
  response.tx = c.tx;
  response.ty = c.ty;
  response.scale = c.scale;
  response.before_median = result.before.median;
  response.before_p95 = result.before.p95;
  response.after_median = result.after.median;
  response.after_p95 = result.after.p95;
  response.inliers = result.inliers;
  response.sufficient = result.sufficient;
  response.message = affineEstimateReport(result);
  response.success = true;
  if (!request.output_file.empty()) {
    const Status written = writeAffineCorrection(request.output_file, c, response.message);
    if (!written) {
      response.success = false;
      response.message += "\nnot written: " + written.message();
    }
  }
  if (request.apply) {
    RectifyConfig config;
    {
      boost::recursive_mutex::scoped_lock lock(config_mutex_);
      config.roll_degrees = c.roll_degrees;
      config.tx = c.tx;
      config.ty = c.ty;
      config.scale = c.scale;
      config.centre_x = c.centre_x;
      config.centre_y = c.centre_y;
    }
    configCb(config, 0);
    config_server_->updateConfig(config);  // tells dynamic_reconfigure clients
  }
  NODELET_INFO("affine estimate from %d pairs%s:\n%s", pairs, request.apply ? " (applied)" : "",
               response.message.c_str());
  return true;
}

// Re-estimates every monitor_period seconds and warns when the estimate moved away from the
// correction in use (the rig was knocked or warmed up). Runs in its own thread: an estimate
// takes a few hundred milliseconds and must not hold up any callback.
void RectifyNodelet::monitor() {
  auto next = std::chrono::steady_clock::now() + std::chrono::duration<double>(monitor_period_);
  while (!stopping_) {
    if (std::chrono::steady_clock::now() < next) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      continue;
    }
    next = std::chrono::steady_clock::now() + std::chrono::duration<double>(monitor_period_);
    AffineEstimate result;
    int pairs = 0;
    if (!estimate(&result, &pairs)) continue;  // no pairs yet, or too few matches: nothing to say
    AffineCorrection current;
    {
      std::lock_guard<std::mutex> lock(correction_mutex_);
      current = correction_;
    }
    const double roll_change = result.correction.roll_degrees - current.roll_degrees;
    const double ty_change = result.correction.ty - current.ty;
    if (std::abs(roll_change) > monitor_roll_threshold_ || std::abs(ty_change) > monitor_shift_threshold_) {
      NODELET_WARN("the stereo rig seems to have moved: a fresh affine estimate from %d pairs is "
                   "roll %.3f deg, ty %.2f px, the correction in use roll %.3f deg, ty %.2f px "
                   "(after it the rows would be %.2f px apart, median); call ~estimate_affine "
                   "with apply: true to take it",
                   pairs, result.correction.roll_degrees, result.correction.ty, current.roll_degrees,
                   current.ty, result.after.median);
      diagnostics_.rejected("rig moved: estimate roll " + std::to_string(result.correction.roll_degrees) +
                            " deg, ty " + std::to_string(result.correction.ty) + " px");
    }
    if (!result.sufficient) NODELET_WARN_THROTTLE(60.0, "%s", result.diagnosis.c_str());
  }
}

void RectifyNodelet::connectCb() {
  std::lock_guard<std::mutex> lock(connect_mutex_);
  for (Camera& camera : cameras_) {
    // (In mode affine the right camera_info_rect needs the left camera_info: a subscriber of
    // either side's outputs keeps both cameras subscribed.)
    const bool wanted =
        camera.rect_pub.getNumSubscribers() > 0 || camera.colour_pub.getNumSubscribers() > 0 ||
        (camera.info_rect_pub && camera.info_rect_pub.getNumSubscribers() > 0) ||
        (mode_ == Mode::kAffine && (cameras_[0].rect_pub.getNumSubscribers() > 0 ||
                                    cameras_[1].rect_pub.getNumSubscribers() > 0 ||
                                    cameras_[0].colour_pub.getNumSubscribers() > 0 ||
                                    cameras_[1].colour_pub.getNumSubscribers() > 0));
    if (!wanted) {
      camera.image_sub.shutdown();
      camera.camera_sub.shutdown();
      continue;
    }
    image_transport::TransportHints hints("raw", ros::TransportHints(), getPrivateNodeHandle());
    const std::string topic = camera.side + "/image_raw";
    if (mode_ == Mode::kNone && !camera.image_sub) {
      camera.image_sub = it_->subscribe(
          topic, 1, boost::bind(&RectifyNodelet::passThrough, this, boost::ref(camera), _1),
          ros::VoidPtr(), hints);
    } else if (mode_ == Mode::kCalibrated && !camera.camera_sub) {
      camera.camera_sub = it_->subscribeCamera(
          topic, 1, boost::bind(&RectifyNodelet::rectify, this, boost::ref(camera), _1, _2),
          ros::VoidPtr(), hints);
    } else if (mode_ == Mode::kAffine && !camera.camera_sub) {
      camera.camera_sub = it_->subscribeCamera(
          topic, 1, boost::bind(&RectifyNodelet::affineRectify, this, boost::ref(camera), _1, _2),
          ros::VoidPtr(), hints);
    }
  }
}

void RectifyNodelet::reject(const Camera& camera, const std::string& reason) {
  NODELET_ERROR_THROTTLE(2.0, "%s frame skipped: %s", camera.side.c_str(), reason.c_str());
  diagnostics_.rejected(camera.side + ": " + reason);
}

Status RectifyNodelet::publish(Camera& camera, const ImageConstPtr& colour) {
  cv::Mat view;
  PixelEncoding encoding;
  Status status = viewImage(*colour, &view, &encoding);
  if (!status) return status;
  if (camera.colour_pub.getNumSubscribers() > 0) camera.colour_pub.publish(colour);
  if (camera.rect_pub.getNumSubscribers() > 0) {
    if (encoding == PixelEncoding::kMono8) {
      camera.rect_pub.publish(colour);  // same message, no copy
    } else {
      // Grey straight into the message (colour to grey; mono16 scaled to 8 bits).
      const boost::shared_ptr<Image> mono = camera.mono_pool.take();
      cv::Mat out = imageMessageView(view.rows, view.cols, CV_8UC1, "mono8", colour->header, mono.get());
      if (encoding == PixelEncoding::kMono16) {
        view.convertTo(out, CV_8U, 1.0 / 256.0);
      } else {
        status = toGrey(view, encoding, &out, &out);
        if (!status) return status;
      }
      camera.rect_pub.publish(ImageConstPtr(mono));
    }
  }
  if (camera.side == "left") diagnostics_.outputPublished();  // the rate of pairs
  return Status::Ok();
}

void RectifyNodelet::passThrough(Camera& camera, const ImageConstPtr& image) {
  std::lock_guard<std::mutex> lock(process_mutex_);
  const auto start = std::chrono::steady_clock::now();
  Status status = checkImageSize(image->width, image->height, max_image_pixels_, "image");
  if (status) status = publish(camera, image);
  if (!status) return reject(camera, status.message());
  diagnostics_.computeTime(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

void RectifyNodelet::rectify(Camera& camera, const ImageConstPtr& image,
                             const CameraInfoConstPtr& info) {
  std::lock_guard<std::mutex> lock(process_mutex_);
  const auto start = std::chrono::steady_clock::now();
  cv::Mat raw;
  PixelEncoding encoding;
  Status status = checkImageSize(image->width, image->height, max_image_pixels_, "image");
  if (status) status = viewImage(*image, &raw, &encoding);
  // K, D, R and P: finite, plausible, and a sane mapping (no garbage from NaN or huge D).
  if (status) status = checkRectificationCalibration(*info, raw.size(), camera.side);
  if (!status) return reject(camera, status.message());
  // Remapped straight into the message.
  const boost::shared_ptr<Image> rectified = camera.rectified_pool.take();
  cv::Mat out = imageMessageView(raw.rows, raw.cols, raw.type(), image->encoding, image->header, rectified.get());
  try {
    camera.model.fromCameraInfo(*info);
    camera.model.rectifyImage(raw, out, interpolation_);
  } catch (const std::exception& e) {  // image_geometry::Exception, cv::Exception
    return reject(camera, std::string("rectification failed: ") + e.what());
  }
  // (A camera_info whose binning or ROI does not match the image gives a map of another size:
  // remap then made a buffer of its own.)
  if (out.data != rectified->data.data()) toImageMessage(out, image->encoding, image->header, rectified.get());
  status = publish(camera, rectified);
  if (!status) return reject(camera, status.message());
  diagnostics_.computeTime(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

void RectifyNodelet::affineRectify(Camera& camera, const ImageConstPtr& image,
                                   const CameraInfoConstPtr& info) {
  std::lock_guard<std::mutex> lock(process_mutex_);
  const auto start = std::chrono::steady_clock::now();
  const bool left = camera.side == "left";
  cv::Mat raw;
  PixelEncoding encoding;
  Status status = checkImageSize(image->width, image->height, max_image_pixels_, "image");
  if (status) status = viewImage(*image, &raw, &encoding);
  if (status) status = checkCameraInfo(*info, raw.size(), camera.side);
  if (!status) return reject(camera, status.message());
  if (left) left_info_ = info;
  if (!left_info_) return reject(camera, "waiting for the left camera_info (the right camera_info_rect needs it)");

  // The raw view for self-calibration, when a pair is due (a copy per interval, not per frame).
  if (recent_pairs_.wants(image->header.stamp)) {
    cv::Mat grey;
    if (toGrey(raw, encoding, &camera.estimation_grey, &grey)) {
      if (grey.depth() == CV_16U) {
        grey.convertTo(camera.estimation_grey, CV_8U, 1.0 / 256.0);
        grey = camera.estimation_grey;
      }
      recent_pairs_.offer(left, image->header.stamp, grey);
    }
  }

  AffineCorrection correction;
  uint64_t version;
  {
    std::lock_guard<std::mutex> correction_lock(correction_mutex_);
    // Refused at start-up: nothing until a valid correction arrives.
    if (!correction_valid_) return reject(camera, "no valid affine correction: " + correction_error_);
    correction = correction_;
    version = correction_version_;
  }
  // The camera_info_rect of this side: the left one is the raw left without distortion and
  // rotation; the right one follows the correction (affineRectifiedCameraInfos()).
  sensor_msgs::CameraInfo rect_info;
  if (left) {
    rect_info = *info;
    rect_info.D.assign(info->D.size(), 0.0);
    rect_info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  } else {
    sensor_msgs::CameraInfo left_rect;
    std::string note;
    status = affineRectifiedCameraInfos(*left_info_, *info, correction, &left_rect, &rect_info, &note);
    if (!status) return reject(camera, "affine camera_info: " + status.message());
    if (!note.empty() && note != last_note_) NODELET_WARN("%s", note.c_str());
    last_note_ = note;
  }
  ImageConstPtr output = image;
  if (!left) {
    if (version != rectifier_version_ || rectifier_.size() != raw.size()) {
      status = rectifier_.configure(correction, raw.size());
      if (!status) return reject(camera, "affine correction refused for this image size: " + status.message());
      rectifier_version_ = version;
    }
    const boost::shared_ptr<Image> rectified = camera.rectified_pool.take();
    cv::Mat out = imageMessageView(raw.rows, raw.cols, raw.type(), image->encoding, image->header, rectified.get());
    status = rectifier_.apply(raw, &out);
    if (!status) return reject(camera, "affine rectification failed: " + status.message());
    output = rectified;
  }
  status = publish(camera, output);
  if (!status) return reject(camera, status.message());
  rect_info.header = info->header;
  if (camera.info_rect_pub.getNumSubscribers() > 0) camera.info_rect_pub.publish(rect_info);
  diagnostics_.computeTime(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
}

}  // namespace embedded_stereo

PLUGINLIB_EXPORT_CLASS(embedded_stereo::RectifyNodelet, nodelet::Nodelet)
