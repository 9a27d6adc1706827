// estimate_affine: flags -> image pairs (+ reference disparities) -> estimateAffineCorrection
// -> report on stdout and the correction YAML with the report as comment lines.
#include "embedded_stereo/tools/estimate_affine.h"

#include <cmath>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/core/rectification/affine_estimation.h"
#include "bag/bag_image_pairs.h"
#include "embedded_stereo/tools/disparity_file.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "embedded_stereo/tools/stereo_options.h"
#include "embedded_stereo/tools/text_file.h"

namespace embedded_stereo {
namespace tools {
namespace {

struct EstimateAffineArguments {
  std::vector<std::string> left, right, reference;
  std::string bag, bag_namespace = "/stereo";
  int bag_pairs = 5;
  double reference_scale = 1.0;  // 8-bit PNG references: disparity = value / scale
  std::string output;
  AffineEstimationOptions options;
  bool help = false;
};

Status parseArguments(int argc, const char* const* argv, EstimateAffineArguments* args) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      args->help = true;
      return Status::Ok();
    }
    if (arg == "--fit-scale") {
      args->options.fit_scale = true;
      continue;
    }
    const bool takes_value = arg == "--left" || arg == "--right" || arg == "--output" ||
                             arg == "--reference-disparity" || arg == "--reference-scale" ||
                             arg == "--features" || arg == "--max-features" ||
                             arg == "--max-disparity" || arg == "--insufficiency-threshold" ||
                             arg == "--insufficiency-significance" ||
                             arg == "--bag" || arg == "--namespace" || arg == "--bag-pairs";
    if (!takes_value) return Status::Error("unknown argument '" + arg + "'");
    if (i + 1 >= argc) return Status::Error(arg + " needs a value");
    const std::string value = argv[++i];
    Status s;
    if (arg == "--left") {
      args->left.push_back(value);
    } else if (arg == "--right") {
      args->right.push_back(value);
    } else if (arg == "--reference-disparity") {
      args->reference.push_back(value);
    } else if (arg == "--output") {
      args->output = value;
    } else if (arg == "--bag") {
      args->bag = value;
    } else if (arg == "--namespace") {
      args->bag_namespace = value;
    } else if (arg == "--bag-pairs") {
      s = parseInt(arg, value, &args->bag_pairs);
      if (s.ok() && args->bag_pairs < 1) s = Status::Error("--bag-pairs must be >= 1");
    } else if (arg == "--features") {
      if (value != "orb" && value != "akaze") return Status::Error("--features must be orb or akaze");
      args->options.features = value;
    } else if (arg == "--max-features") {
      s = parseInt(arg, value, &args->options.max_features);
    } else if (arg == "--max-disparity") {
      s = parseDouble(arg, value, &args->options.max_disparity);
    } else if (arg == "--insufficiency-threshold") {
      s = parseDouble(arg, value, &args->options.insufficiency_threshold);
    } else if (arg == "--insufficiency-significance") {
      s = parseDouble(arg, value, &args->options.insufficiency_significance);
    } else if (arg == "--reference-scale") {
      s = parseDouble(arg, value, &args->reference_scale);
      if (s.ok() && !(args->reference_scale > 0)) s = Status::Error("--reference-scale must be positive");
    }
    if (!s.ok()) return s;
  }
  if (args->bag.empty() && (args->left.empty() || args->right.empty()))
    return Status::Error("--left and --right (or --bag) are required");
  if (args->left.size() != args->right.size()) {
    return Status::Error("--left is given " + std::to_string(args->left.size()) + " times but --right " +
                         std::to_string(args->right.size()) + " times (one of each per pair)");
  }
  if (!args->reference.empty() && !args->bag.empty())
    return Status::Error("--reference-disparity is for --left/--right pairs, not --bag");
  if (!args->reference.empty() && args->reference.size() != args->left.size()) {
    return Status::Error("--reference-disparity is given " + std::to_string(args->reference.size()) +
                         " times for " + std::to_string(args->left.size()) +
                         " pairs (none, or one per pair in the order of the pairs)");
  }
  if (args->output.empty()) return Status::Error("--output FILE.yaml is required");
  return Status::Ok();
}

Status readImage(const std::string& path, cv::Mat* image) {
  try {
    *image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Status::Error("cannot read image '" + path + "': " + e.what());
  }
  if (image->empty()) return Status::Error("cannot read image '" + path + "'");
  return Status::Ok();
}

// .pfm and 16-bit .png as disparity_file.h writes them; an 8-bit .png as the Middlebury / Aloe
// ground truth stores it: value / scale pixels, 0 = unknown.
Status readReference(const std::string& path, double scale, cv::Mat* disparity) {
  cv::Mat image;
  if (path.size() > 4 && path.compare(path.size() - 4, 4, ".png") == 0) {
    const Status s = readImage(path, &image);
    if (!s.ok()) return s;
    if (image.type() == CV_8UC1) {
      image.convertTo(*disparity, CV_32F, 1.0 / scale);
      return Status::Ok();
    }
  }
  return readDisparityFile(path, disparity);
}

}  // namespace

std::string estimateAffineUsage() {
  return "usage: estimate_affine --left L --right R [--left L2 --right R2 ...] --output FILE.yaml\n"
         "                       [--bag FILE [--namespace /stereo] [--bag-pairs 5]]\n"
         "                       [--features orb|akaze] [--fit-scale] [--reference-disparity D ...]\n"
         "\n"
         "Estimates the affine correction of the right camera (roll, ty, tx, optionally scale) from\n"
         "image features of one or more stereo pairs so that matched points share a row, prints the\n"
         "vertical misalignment before and after, and writes the YAML that the rectify nodelet's\n"
         "`affine` mode and `stereo_match --affine` read (the report as comment lines on top).\n"
         "  --left FILE, --right FILE      one pair (repeat for more; all of one size)\n"
         "  --bag FILE                     pairs from a bag: NS/left/image_raw and NS/right/image_raw\n"
         "                                 with equal stamps, --bag-pairs of them spread over the bag\n"
         "  --namespace NS, --bag-pairs N  the bag's topic namespace [/stereo], pairs used [5]\n"
         "  --output FILE.yaml             the correction (config/affine_identity.yaml lists the keys)\n"
         "  --features orb|akaze           features matched between the views [orb]\n"
         "  --max-features N               strongest features kept per image [5000]\n"
         "  --fit-scale                    also fit a scale (a focal-length difference) [off]\n"
         "  --max-disparity PIXELS         largest disparity of a match [a quarter of the width]\n"
         "  --reference-disparity FILE     a disparity of the left view per pair (ground truth or a\n"
         "                                 good earlier result; .pfm, 16-bit .png x 256, or 8-bit .png\n"
         "                                 in pixels / --reference-scale): tx makes disparities agree\n"
         "                                 with it; without it tx stays 0 (rows cannot determine it)\n"
         "  --reference-scale S            8-bit .png references hold disparity x S [1]\n"
         "  --insufficiency-threshold PX   affine is called not enough when a position-dependent term\n"
         "                                 of the residual after the fit (pitch y^2, yaw x*y, lens x^2;\n"
         "                                 scale y without --fit-scale) changes the rows by at least\n"
         "                                 PX across the image [0.4] ...\n"
         "  --insufficiency-significance Z ... and by at least Z times its own standard error (from\n"
         "                                 the matches: noise, uneven coverage) [5]\n"
         "  -h, --help                     this text\n"
         "Exit status: 0 written; 1 failed (unreadable input, different sizes, too few matches,\n"
         "write error); 2 bad arguments; 3 written, but an affine correction is not enough for this\n"
         "rig (pitch / yaw / lens: use `calibrated` mode with a full calibration; the report lists\n"
         "each term's swing and standard error).\n";
}

int runEstimateAffine(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  EstimateAffineArguments args;
  const Status parsed = parseArguments(argc, argv, &args);
  if (args.help) {
    out << estimateAffineUsage();
    return kExitOk;
  }
  if (!parsed.ok()) {
    err << "estimate_affine: " << parsed.message() << "\n\n" << estimateAffineUsage();
    return kExitBadUsage;
  }
  Status s = checkWritableFile(args.output, "output");
  if (!s.ok()) {
    err << "estimate_affine: " << s.message() << "\n";
    return kExitFailure;
  }
  std::vector<AffineEstimationPair> pairs(args.left.size());
  std::vector<std::string> sources;
  for (size_t i = 0; i < args.left.size(); ++i) sources.push_back(args.left[i] + " | " + args.right[i]);
  for (size_t i = 0; i < args.left.size(); ++i) {
    s = readImage(args.left[i], &pairs[i].left);
    if (s.ok()) s = readImage(args.right[i], &pairs[i].right);
    if (s.ok() && !args.reference.empty()) {
      s = readReference(args.reference[i], args.reference_scale, &pairs[i].reference_disparity);
    }
    if (!s.ok()) {
      err << "estimate_affine: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  if (!args.bag.empty()) {
    std::vector<BagImagePair> bag_pairs;
    s = readBagImagePairs(args.bag, args.bag_namespace, args.bag_pairs, &bag_pairs);
    if (!s.ok()) {
      err << "estimate_affine: " << s.message() << "\n";
      return kExitFailure;
    }
    for (const BagImagePair& b : bag_pairs) {
      AffineEstimationPair pair;
      pair.left = b.left;
      pair.right = b.right;
      pairs.push_back(pair);
      sources.push_back(args.bag + " at " + std::to_string(b.stamp.toSec()));
    }
  }
  AffineEstimate estimate;
  s = estimateAffineCorrection(pairs, args.options, &estimate);
  if (!s.ok()) {
    err << "estimate_affine: " << s.message() << "\n";
    return kExitFailure;
  }
  const std::string report = affineEstimateReport(estimate);
  std::ostringstream comment;
  comment << "estimate_affine from " << pairs.size() << (pairs.size() == 1 ? " pair" : " pairs") << " ("
          << pairs[0].left.cols << "x" << pairs[0].left.rows << ", " << args.options.features
          << (args.options.fit_scale ? ", scale fitted" : "") << "):\n";
  for (const std::string& source : sources) comment << "  " << source << "\n";
  comment << report;
  s = writeAffineCorrection(args.output, estimate.correction, comment.str());
  if (!s.ok()) {
    err << "estimate_affine: " << s.message() << "\n";
    return kExitFailure;
  }
  out << report << "output: " << args.output << "\n";
  if (!estimate.sufficient) {
    err << "estimate_affine: " << estimate.diagnosis << "\n";
    return kExitAffineInsufficient;
  }
  return kExitOk;
}

}  // namespace tools
}  // namespace embedded_stereo
