// stereo_calibrate: argument parsing, image loading and reporting around the core's
// chessboard calibration; the camera_info conversion and the residual table.
#include "embedded_stereo/tools/stereo_calibrate.h"

#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>

#include "embedded_stereo/ros/stereo_geometry.h"
#include "embedded_stereo/tools/camera_info_yaml.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "embedded_stereo/tools/stereo_options.h"

namespace embedded_stereo {
namespace tools {
namespace {

struct StereoCalibrateArguments {
  std::vector<std::string> lefts, rights;  // from --left / --right
  std::vector<std::string> lists;          // --list files, read after the arguments
  std::string output_dir;
  ChessboardCalibrationOptions calibration;
  AffineEstimationOptions affine = stereoCalibrateAffineOptions();
  bool help = false;
};

// "9x6" -> 9 columns, 6 rows of inner corners.
Status parseBoardSize(const std::string& text, cv::Size* size) {
  int columns = 0, rows = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &columns, &x, &rows, &extra) != 3 ||
      (x != 'x' && x != 'X') || columns < 2 || rows < 2 || columns > 1000 || rows > 1000) {
    return Status::Error("--board '" + text +
                         "': expected COLUMNSxROWS of inner corners, each 2..1000 (e.g. 9x6)");
  }
  *size = cv::Size(columns, rows);
  return Status::Ok();
}

Status parseArguments(int argc, const char* const* argv, StereoCalibrateArguments* a) {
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
    else if (flag == "--list") a->lists.push_back(value);
    else if (flag == "--board") s = parseBoardSize(value, &a->calibration.board_size);
    else if (flag == "--square") s = parseDouble("--square", value, &a->calibration.square_size);
    else if (flag == "--alpha") s = parseDouble("--alpha", value, &a->calibration.alpha);
    else if (flag == "--output-dir") a->output_dir = value;
    else if (flag == "--features") a->affine.features = value;
    else if (flag == "--max-features") s = parseInt("--max-features", value, &a->affine.max_features);
    else return Status::Error("unknown flag '" + flag + "'");
    if (!s.ok()) return s;
  }
  if (a->lefts.empty() && a->lists.empty()) {
    return Status::Error("no image pairs (use --left/--right or --list)");
  }
  if (a->lefts.size() != a->rights.size()) {
    return Status::Error("as many --right as --left images are needed");
  }
  if (a->output_dir.empty()) return Status::Error("--output-dir is required");
  if (a->affine.features != "orb" && a->affine.features != "akaze") {
    return Status::Error("--features must be orb or akaze");
  }
  if (a->affine.max_features < 10 || a->affine.max_features > 100000) {
    return Status::Error("--max-features must be in 10..100000");
  }
  const Status options = checkChessboardCalibrationOptions(a->calibration);
  if (!options.ok()) return Status::Error("bad option: " + options.message());
  return Status::Ok();
}

std::string fileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

std::string number(double value, int decimals) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(decimals) << value;
  return text.str();
}

std::string residualRow(const std::string& name, const VerticalMisalignment& m) {
  return "| " + name + " | " + number(m.median, 2) + " | " + number(m.p95, 2) + " | " +
         std::to_string(m.points) + " |\n";
}

}  // namespace

AffineEstimationOptions stereoCalibrateAffineOptions() {
  AffineEstimationOptions options;
  options.features = "orb";
  options.max_features = 1000;
  return options;
}

sensor_msgs::CameraInfo cameraInfoFromCalibration(const CameraCalibration& camera,
                                                  const cv::Size& image_size) {
  sensor_msgs::CameraInfo info;
  info.width = static_cast<uint32_t>(image_size.width);
  info.height = static_cast<uint32_t>(image_size.height);
  info.distortion_model = "plumb_bob";
  const cv::Mat D = camera.D.reshape(1, 1);
  for (int i = 0; i < D.cols; ++i) info.D.push_back(D.at<double>(0, i));
  for (int i = 0; i < 9; ++i) info.K[i] = camera.K.at<double>(i / 3, i % 3);
  for (int i = 0; i < 9; ++i) info.R[i] = camera.R.at<double>(i / 3, i % 3);
  for (int i = 0; i < 12; ++i) info.P[i] = camera.P.at<double>(i / 4, i % 4);
  return info;
}

Status checkCalibratedPair(const sensor_msgs::CameraInfo& left, const sensor_msgs::CameraInfo& right,
                           double* baseline) {
  const cv::Size left_size(static_cast<int>(left.width), static_cast<int>(left.height));
  const cv::Size right_size(static_cast<int>(right.width), static_cast<int>(right.height));
  Status s = checkRectificationCalibration(left, left_size, "left");
  if (s.ok()) s = checkRectificationCalibration(right, right_size, "right");
  StereoGeometry geometry;
  if (s.ok()) s = stereoGeometryFromCameraInfo(left, right, left_size, right_size, &geometry);
  if (s.ok() && baseline) *baseline = geometry.baseline;
  return s;
}

Status measureRigResiduals(const std::vector<ChessboardPair>& pairs,
                           const std::vector<ChessboardCorners>& views,
                           const StereoCalibration& calibration,
                           const AffineEstimationOptions& affine_options, RigResidualTable* table) {
  RigResidualTable result;
  std::vector<cv::Point2f> left, right;
  allCorners(views, &left, &right);
  if (left.empty()) return Status::Error("no chessboard corners to measure");
  result.none = rowMisalignment(left, right);
  Status s = rectifiedMisalignment(views, calibration, &result.calibrated);
  if (!s.ok()) return s;
  std::vector<AffineEstimationPair> images;
  for (const ChessboardPair& pair : pairs) {
    AffineEstimationPair image;
    image.left = pair.left;
    image.right = pair.right;
    images.push_back(image);
  }
  s = estimateAffineCorrection(images, affine_options, &result.affine_estimate);
  if (!s.ok()) return Status::Error("affine estimation failed: " + s.message());
  result.affine = verticalMisalignment(left, right, result.affine_estimate.correction,
                                       calibration.image_size);
  *table = result;
  return Status::Ok();
}

std::string rigResidualTableText(const RigResidualTable& table) {
  const AffineCorrection& c = table.affine_estimate.correction;
  std::string text =
      "| correction | median (px) | p95 (px) | corners |\n"
      "| --- | --- | --- | --- |\n" +
      residualRow("none (raw corners)", table.none) +
      residualRow("affine, estimated from features (roll " + number(c.roll_degrees, 3) +
                      " deg, ty " + number(c.ty, 2) + " px" +
                      (c.scale != 1.0 ? ", scale " + number(c.scale, 4) : std::string()) + ")",
                  table.affine) +
      residualRow("calibrated (K, D, R, P)", table.calibrated);
  text += "\naffine estimate: " + std::to_string(table.affine_estimate.inliers) + " of " +
          std::to_string(table.affine_estimate.matches) + " feature matches inliers; " +
          (table.affine_estimate.sufficient ? "affine called sufficient"
                                            : "affine called insufficient") +
          " (position dependence " + number(table.affine_estimate.position_dependence, 2) +
          " px)";
  if (!table.affine_estimate.diagnosis.empty()) text += ": " + table.affine_estimate.diagnosis;
  text += "\n";
  return text;
}

Status readStereoImageList(const std::string& path, std::vector<std::string>* lefts,
                           std::vector<std::string>* rights) {
  std::vector<std::string> names;
  try {
    cv::FileStorage list(path, cv::FileStorage::READ);
    if (!list.isOpened()) return Status::Error("cannot read image list '" + path + "'");
    const cv::FileNode node = list["imagelist"];
    if (node.type() != cv::FileNode::SEQ) {
      return Status::Error("'" + path + "' has no 'imagelist' sequence of file names");
    }
    for (cv::FileNodeIterator it = node.begin(); it != node.end(); ++it) {
      if (!(*it).isString()) return Status::Error("'" + path + "': imagelist entries must be file names");
      names.push_back(static_cast<std::string>(*it));
    }
  } catch (const cv::Exception& e) {
    return Status::Error("cannot parse image list '" + path + "': " + e.what());
  }
  if (names.empty() || names.size() % 2 != 0) {
    return Status::Error("'" + path + "' lists " + std::to_string(names.size()) +
                         " images; left and right alternate, so an even number > 0 is needed");
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  for (size_t i = 0; i < names.size(); ++i) {
    const std::filesystem::path name(names[i]);
    const std::string resolved = name.is_absolute() || dir.empty() ? name.string() : (dir / name).string();
    (i % 2 == 0 ? lefts : rights)->push_back(resolved);
  }
  return Status::Ok();
}

std::string stereoCalibrateUsage() {
  return "usage: stereo_calibrate (--list LIST.xml | --left L1 --right R1 [--left L2 --right R2 ...])\n"
         "                        --output-dir DIR [--board 9x6] [--square 0.025] [--alpha 0]\n"
         "                        [--features orb|akaze] [--max-features N]\n"
         "\n"
         "Calibrates a stereo rig from chessboard pairs (cv::stereoCalibrate, cv::stereoRectify)\n"
         "and writes DIR/left.yaml and DIR/right.yaml (camera_calibration format, plumb_bob) for\n"
         "the rectify nodelet's calibrated mode. Prints the RMS reprojection error, the baseline\n"
         "and the vertical residual of the corners without correction, after the affine\n"
         "correction estimated from image features, and after calibrated rectification.\n"
         "  --list FILE      OpenCV image list (as stereo_calib.xml: left and right alternate;\n"
         "                   relative to the list's folder)\n"
         "  --board WxH      inner corners of the board, columns x rows (default 9x6)\n"
         "  --square S       side of a square, metres (default 0.025): the baseline's unit\n"
         "  --alpha A        rectification scaling: 0 only valid pixels, 1 all pixels (default 0)\n"
         "  --features F     features of the affine estimate (default orb)\n"
         "  --max-features N features per image of the affine estimate (default 1000)\n"
         "Pairs where either view does not show the whole board are skipped and named.\n"
         "Exit status: 0 ok; 1 unreadable list or image, calibration failed or refused by the\n"
         "pipeline's checks, files not written; 2 bad arguments.\n";
}

int runStereoCalibrate(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  StereoCalibrateArguments args;
  const Status parsed = parseArguments(argc, argv, &args);
  if (args.help) {
    out << stereoCalibrateUsage();
    return kExitOk;
  }
  if (!parsed.ok()) {
    err << "stereo_calibrate: " << parsed.message() << "\n\n" << stereoCalibrateUsage();
    return kExitBadUsage;
  }
  for (const std::string& list : args.lists) {
    const Status read = readStereoImageList(list, &args.lefts, &args.rights);
    if (!read.ok()) {
      err << "stereo_calibrate: " << read.message() << "\n";
      return kExitFailure;
    }
  }
  std::vector<ChessboardPair> pairs(args.lefts.size());
  for (size_t i = 0; i < pairs.size(); ++i) {
    pairs[i].name = fileName(args.lefts[i]) + " / " + fileName(args.rights[i]);
    pairs[i].left = cv::imread(args.lefts[i], cv::IMREAD_GRAYSCALE);
    pairs[i].right = cv::imread(args.rights[i], cv::IMREAD_GRAYSCALE);
    for (const auto& image : {std::make_pair(&pairs[i].left, &args.lefts[i]),
                              std::make_pair(&pairs[i].right, &args.rights[i])}) {
      if (image.first->empty()) {
        err << "stereo_calibrate: cannot read image '" << *image.second << "'\n";
        return kExitFailure;
      }
    }
  }
  StereoCalibration calibration;
  Status s = calibrateStereoFromChessboards(pairs, args.calibration, &calibration);
  if (!s.ok()) {
    err << "stereo_calibrate: " << s.message() << "\n";
    return kExitFailure;
  }
  const cv::Size& size = calibration.image_size;
  const sensor_msgs::CameraInfo left = cameraInfoFromCalibration(calibration.left, size);
  const sensor_msgs::CameraInfo right = cameraInfoFromCalibration(calibration.right, size);
  double baseline = 0.0;
  s = checkCalibratedPair(left, right, &baseline);
  if (!s.ok()) {
    err << "stereo_calibrate: the calibration would be refused by the pipeline: " << s.message()
        << "\n";
    return kExitFailure;
  }
  std::error_code error;
  std::filesystem::create_directories(args.output_dir, error);
  const std::string left_path = (std::filesystem::path(args.output_dir) / "left.yaml").string();
  const std::string right_path = (std::filesystem::path(args.output_dir) / "right.yaml").string();
  s = saveCameraInfoYaml(left_path, left, "left");
  if (s.ok()) s = saveCameraInfoYaml(right_path, right, "right");
  if (!s.ok()) {
    err << "stereo_calibrate: " << s.message() << "\n";
    return kExitFailure;
  }

  out << "pairs: " << calibration.views.size() << " of " << pairs.size() << " show the "
      << args.calibration.board_size.width << "x" << args.calibration.board_size.height
      << " board in both views\n";
  for (const std::string& skipped : calibration.skipped) out << "  skipped " << skipped << "\n";
  out << "image size: " << size.width << "x" << size.height << "\n"
      << "RMS reprojection error: " << number(calibration.rms, 3) << " px (stereo), "
      << number(calibration.left_rms, 3) << " px (left alone), " << number(calibration.right_rms, 3)
      << " px (right alone)\n"
      << "baseline: " << number(baseline, 5) << " m (from --square " << args.calibration.square_size
      << " m)\n"
      << "rectified: f " << number(left.P[0], 2) << " px, principal point (" << number(left.P[2], 2)
      << ", " << number(left.P[6], 2) << "), alpha " << args.calibration.alpha << "\n"
      << "wrote " << left_path << " and " << right_path << "\n\n";
  RigResidualTable table;
  s = measureRigResiduals(pairs, calibration.views, calibration, args.affine, &table);
  if (!s.ok()) {
    // The calibration is written and good; only the comparison is missing.
    out << "vertical residual table not available: " << s.message() << "\n";
    VerticalMisalignment calibrated;
    if (rectifiedMisalignment(calibration.views, calibration, &calibrated).ok()) {
      out << "calibrated vertical residual: median " << number(calibrated.median, 2) << " px, p95 "
          << number(calibrated.p95, 2) << " px (" << calibrated.points << " corners)\n";
    }
    return kExitOk;
  }
  out << "vertical residual |y_left - y_right| of the chessboard corners:\n\n"
      << rigResidualTableText(table);
  return kExitOk;
}

}  // namespace tools
}  // namespace embedded_stereo
