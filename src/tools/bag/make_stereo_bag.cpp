// make_stereo_bag: argument parsing around writeStereoBag().
#include "embedded_stereo/tools/make_stereo_bag.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <ros/names.h>

#include "embedded_stereo/ros/stereo_geometry.h"

#include "embedded_stereo/tools/camera_info_yaml.h"
#include "embedded_stereo/tools/stereo_bag.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "embedded_stereo/tools/stereo_options.h"
#include "embedded_stereo/tools/text_file.h"

namespace embedded_stereo {
namespace tools {
namespace {

struct MakeStereoBagArguments {
  std::vector<std::string> lefts, rights;
  std::string left_info, right_info;
  std::string left_frame_id = "stereo_left_optical";
  std::string right_frame_id = "stereo_right_optical";
  StereoBagOptions bag;
  bool help = false;
};

// Reads "LEFT RIGHT" lines (blank lines and # comments skipped); relative paths are taken
// relative to the list file's folder.
Status readPairList(const std::string& path, MakeStereoBagArguments* args) {
  std::string text;
  const Status read = readTextFile(path, "pair list", &text);
  if (!read.ok()) return read;
  std::istringstream in(text);
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "" : path.substr(0, slash + 1);
  const auto resolve = [&dir](const std::string& p) { return p.empty() || p[0] == '/' ? p : dir + p; };
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    std::istringstream words(line);
    std::string left, right, extra;
    if (!(words >> left)) continue;
    if (!(words >> right) || (words >> extra)) {
      return Status::Error(path + ":" + std::to_string(number) + ": expected 'LEFT RIGHT'");
    }
    args->lefts.push_back(resolve(left));
    args->rights.push_back(resolve(right));
  }
  return Status::Ok();
}

// Whether `ns` is a ROS graph namespace the topics can live in: "" or "/", or names of letters,
// digits and underscores, each starting with a letter, separated by single slashes, with an
// optional leading slash (ros::names::validate alone lets "//" and a trailing "/" through).
bool isGraphNamespace(const std::string& ns, std::string* error) {
  if (!ros::names::validate(ns, *error)) return false;
  if (ns.empty() || ns == "/") return true;
  std::string rest = ns[0] == '/' ? ns.substr(1) : ns;
  std::istringstream parts(rest);
  std::string part;
  int count = 0;
  while (std::getline(parts, part, '/')) {
    ++count;
    if (part.empty() || !std::isalpha(static_cast<unsigned char>(part[0]))) {
      *error = "each part must start with a letter";
      return false;
    }
    for (char c : part) {
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') {
        *error = std::string("'") + c + "' is not allowed (letters, digits, '_')";
        return false;
      }
    }
  }
  if (rest.back() == '/' || count == 0) {
    *error = "no trailing '/'";
    return false;
  }
  return true;
}

Status parseArguments(int argc, const char* const* argv, MakeStereoBagArguments* a) {
  double start_seconds = a->bag.start.toSec();
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "-h" || flag == "--help") {
      a->help = true;
      return Status::Ok();
    }
    if (i + 1 >= argc) return Status::Error("unknown flag or missing value: '" + flag + "'");
    const std::string value = argv[++i];
    Status s;
    if (flag == "--left") a->lefts.push_back(value);
    else if (flag == "--right") a->rights.push_back(value);
    else if (flag == "--list") s = readPairList(value, a);
    else if (flag == "--left-info") a->left_info = value;
    else if (flag == "--right-info") a->right_info = value;
    else if (flag == "--rate") s = parseDouble("--rate", value, &a->bag.rate_hz);
    else if (flag == "--loop") s = parseInt("--loop", value, &a->bag.loops);
    else if (flag == "--output") a->bag.path = value;
    else if (flag == "--encoding") a->bag.encoding = value;
    else if (flag == "--namespace") a->bag.topic_namespace = value;
    else if (flag == "--frame-id") a->left_frame_id = value;
    else if (flag == "--right-frame-id") a->right_frame_id = value;
    else if (flag == "--start") s = parseDouble("--start", value, &start_seconds);
    else return Status::Error("unknown flag '" + flag + "'");
    if (!s.ok()) return s;
  }
  if (a->lefts.empty()) return Status::Error("no image pairs (use --left/--right or --list)");
  if (a->lefts.size() != a->rights.size()) {
    return Status::Error("as many --right as --left images are needed");
  }
  if (a->left_info.empty() || a->right_info.empty()) {
    return Status::Error("--left-info and --right-info are required");
  }
  if (a->bag.path.empty()) return Status::Error("--output is required");
  if (!(a->bag.rate_hz > 0)) return Status::Error("--rate must be > 0");
  if (a->bag.loops < 1) return Status::Error("--loop must be >= 1");
  if (a->bag.encoding != "bgr8" && a->bag.encoding != "mono8" && a->bag.encoding != "rgb8") {
    return Status::Error("--encoding must be bgr8, rgb8 or mono8");
  }
  if (!(start_seconds >= 0) || start_seconds > 4e9) return Status::Error("--start out of range");
  std::string name_error;
  if (!isGraphNamespace(a->bag.topic_namespace, &name_error)) {
    return Status::Error("--namespace '" + a->bag.topic_namespace + "' is not a valid ROS name: " +
                         name_error);
  }
  if (a->left_frame_id.empty() || a->right_frame_id.empty()) {
    return Status::Error("--frame-id and --right-frame-id must not be empty");
  }
  a->bag.start = ros::Time(start_seconds);
  return Status::Ok();
}

}  // namespace

std::string makeStereoBagUsage() {
  return "usage: make_stereo_bag --left A.png --right B.png [--left C.png --right D.png ...]\n"
         "                       [--list PAIRS.txt] --left-info left.yaml --right-info right.yaml\n"
         "                       --output out.bag [--rate HZ] [--loop N] [--encoding bgr8|rgb8|mono8]\n"
         "                       [--frame-id LEFT_FRAME] [--right-frame-id RIGHT_FRAME]\n"
         "                       [--namespace /stereo] [--start SECONDS]\n"
         "\n"
         "Writes <namespace>/{left,right}/{image_raw,camera_info}; frame i (pairs in order, the\n"
         "list written --loop times) is stamped start + i / rate, the same for left and right.\n"
         "  --list FILE      'LEFT RIGHT' per line (relative to the list's folder)\n"
         "  --left-info, --right-info  camera_calibration YAML (as camera_info_manager reads)\n"
         "  defaults: --rate 10, --loop 1, --encoding bgr8, --frame-id stereo_left_optical,\n"
         "            --right-frame-id stereo_right_optical, --namespace /stereo, --start 1600000000\n"
         "Exit status: 0 ok, 1 writing failed (unreadable image, bad calibration), 2 bad arguments.\n";
}

int runMakeStereoBag(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  MakeStereoBagArguments args;
  const Status parsed = parseArguments(argc, argv, &args);
  if (args.help) {
    out << makeStereoBagUsage();
    return kExitOk;
  }
  if (!parsed.ok()) {
    err << "make_stereo_bag: " << parsed.message() << "\n\n" << makeStereoBagUsage();
    return kExitBadUsage;
  }
  sensor_msgs::CameraInfo left_info, right_info;
  Status s = loadCameraInfoYaml(args.left_info, &left_info);
  if (s.ok()) s = loadCameraInfoYaml(args.right_info, &right_info);
  if (!s.ok()) {
    err << "make_stereo_bag: " << s.message() << "\n";
    return kExitFailure;
  }
  left_info.header.frame_id = args.left_frame_id;
  right_info.header.frame_id = args.right_frame_id;
  // What the pipeline would refuse is refused here, before a bag of it is written: every
  // value of K, D, R, P finite and plausible, one rectified pair with a positive baseline.
  const cv::Size size(static_cast<int>(left_info.width), static_cast<int>(left_info.height));
  StereoGeometry geometry;
  s = checkRectificationCalibration(left_info, size, "left");
  if (s.ok()) {
    s = checkRectificationCalibration(
        right_info, cv::Size(static_cast<int>(right_info.width), static_cast<int>(right_info.height)),
        "right");
  }
  if (s.ok()) {
    s = stereoGeometryFromCameraInfo(left_info, right_info, size,
                                     cv::Size(static_cast<int>(right_info.width),
                                              static_cast<int>(right_info.height)),
                                     &geometry);
  }
  if (!s.ok()) {
    err << "make_stereo_bag: calibration refused: " << s.message() << "\n";
    return kExitFailure;
  }

  std::vector<StereoBagFrame> frames(args.lefts.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    frames[i].left = cv::imread(args.lefts[i], cv::IMREAD_COLOR);
    frames[i].right = cv::imread(args.rights[i], cv::IMREAD_COLOR);
    for (const auto& image : {std::make_pair(&frames[i].left, &args.lefts[i]),
                              std::make_pair(&frames[i].right, &args.rights[i])}) {
      if (image.first->empty()) {
        err << "make_stereo_bag: cannot read image '" << *image.second << "'\n";
        return kExitFailure;
      }
    }
    frames[i].left_info = left_info;
    frames[i].right_info = right_info;
  }
  int written = 0;
  s = writeStereoBag(frames, args.bag, &written);
  if (!s.ok()) {
    err << "make_stereo_bag: " << s.message() << "\n";
    return kExitFailure;
  }
  out << "wrote " << written << " stereo frames to " << args.bag.path << "\n";
  return kExitOk;
}

}  // namespace tools
}  // namespace embedded_stereo
