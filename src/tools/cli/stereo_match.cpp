// stereo_match: flags -> StereoOptions -> CpuBackend + ConfidenceFilter -> disparity file.
#include "embedded_stereo/tools/stereo_match.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <sstream>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/grey_image.h"
#include "embedded_stereo/core/rectification/affine_rectifier.h"
#include "embedded_stereo/core/sad_matcher.h"
#include "embedded_stereo/tools/disparity_file.h"
#include "embedded_stereo/tools/stereo_options.h"
#include "embedded_stereo/tools/text_file.h"

namespace embedded_stereo {
namespace tools {
namespace {

struct StereoMatchArguments {
  std::string left, right, output;
  int repeat = 0;  // 0: a single run, no timing line
  bool help = false;
  bool print_config = false;  // print the effective options as YAML instead of matching
  StereoOptions options;
  std::string backend = "embedded_stereo/cpu";
  BackendSettings backend_settings;  // --device, --fallback, --device-timeout
  std::string affine;                // --affine FILE.yaml: correction of the right image
  AffineCorrection affine_correction;
};

// Flags of the tool itself (besides one flag per option of the table).
bool takesValue(const std::string& flag) {
  return flag == "left" || flag == "right" || flag == "output" || flag == "config" ||
         flag == "repeat" || flag == "backend" || flag == "device" || flag == "fallback" ||
         flag == "device-timeout" || flag == "affine";
}

// Parses argv in order: --config loads its YAML where it stands and --raw switches off what
// it names where it stands, so later flags override both.
Status parseArguments(int argc, const char* const* argv, StereoMatchArguments* args) {
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      args->help = true;
      return Status::Ok();
    }
    if (arg.rfind("--", 0) != 0) return Status::Error("unexpected argument '" + arg + "'");
    std::string flag = arg.substr(2), value;
    bool has_value = false;
    const auto eq = flag.find('=');
    if (eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
      has_value = true;
    }
    if (flag == "raw") {
      if (has_value) return Status::Error("--raw takes no value");
      setRawMatching(&args->options);
      continue;
    }
    if (flag == "print-config") {
      if (has_value) return Status::Error("--print-config takes no value");
      args->print_config = true;
      continue;
    }
    std::string parameter = flag;
    std::replace(parameter.begin(), parameter.end(), '-', '_');
    const OptionField* field = findOptionField(parameter);
    if (!field && !takesValue(flag)) return Status::Error("unknown flag '--" + flag + "'");
    if (!has_value) {
      if (i + 1 >= argc) return Status::Error("--" + flag + " needs a value");
      value = argv[++i];
    }
    if (field) {
      const Status s = field->set(value, &args->options);
      if (!s.ok()) return Status::Error("--" + flag + ": " + s.message());
    } else if (flag == "left") {
      args->left = value;
    } else if (flag == "right") {
      args->right = value;
    } else if (flag == "output") {
      args->output = value;
    } else if (flag == "config") {
      const Status s = loadOptionsYamlFile(value, &args->options);
      if (!s.ok()) return s;
    } else if (flag == "affine") {
      const Status s = readAffineCorrection(value, &args->affine_correction);
      if (!s.ok()) return Status::Error("--affine: " + s.message());
      args->affine = value;
    } else if (flag == "backend") {
      if (value != "embedded_stereo/cpu" && value != "embedded_stereo/fpga") {
        return Status::Error("--backend '" + value + "': use embedded_stereo/cpu or embedded_stereo/fpga");
      }
      args->backend = value;
    } else if (flag == "device" || flag == "fallback" || flag == "device-timeout") {
      args->backend_settings[flag == "device-timeout" ? "device_timeout" : flag] = value;
    } else if (flag == "repeat") {
      const Status s = parseInt("--repeat", value, &args->repeat);
      if (!s.ok()) return s;
      if (args->repeat < 1) return Status::Error("--repeat must be >= 1");
    }
  }
  if (!args->backend_settings.empty() && args->backend != "embedded_stereo/fpga") {
    return Status::Error("--device, --fallback and --device-timeout go with --backend embedded_stereo/fpga");
  }
  if (args->print_config) return validate(args->options);
  if (args->left.empty() || args->right.empty()) {
    return Status::Error("--left and --right are required");
  }
  if (!args->output.empty() && !isDisparityFileName(args->output)) {
    return Status::Error("--output must end in .pfm or .png");
  }
  return validate(args->options);
}

// Reads an image file as it is stored and names its encoding.
Status readImage(const std::string& path, cv::Mat* image, PixelEncoding* encoding) {
  try {
    *image = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Status::Error("cannot read image '" + path + "': " + e.what());
  }
  if (image->empty()) return Status::Error("cannot read image '" + path + "'");
  switch (image->type()) {
    case CV_8UC1: *encoding = PixelEncoding::kMono8; return Status::Ok();
    case CV_16UC1: *encoding = PixelEncoding::kMono16; return Status::Ok();
    case CV_8UC3: *encoding = PixelEncoding::kBgr8; return Status::Ok();
    case CV_8UC4: *encoding = PixelEncoding::kBgra8; return Status::Ok();
    default:
      return Status::Error("image '" + path + "' has an unsupported pixel type (use 8-bit grey or "
                           "colour, or 16-bit grey)");
  }
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

std::string stereoMatchUsage() {
  std::ostringstream u;
  u << "usage: stereo_match --left FILE --right FILE [--output FILE.pfm|FILE.png] [options]\n"
       "\n"
       "Matches a rectified stereo pair with a matching backend and the confidence filter.\n"
       "  --left FILE, --right FILE  input images (8-bit grey or colour, 16-bit grey)\n"
       "  --output FILE              .pfm: float disparity, invalid = inf;\n"
       "                             .png: uint16 disparity x 256, invalid = 0\n"
       "  --config FILE.yaml         options as in config/default.yaml (flags after it override it)\n"
       "  --raw                      plain winner-take-all SAD: no prefilter, no subpixel, no checks\n"
       "  --affine FILE.yaml         affine rectification of the right image before matching, as the\n"
       "                             rectify nodelet's `affine` mode (config/affine_identity.yaml,\n"
       "                             estimate_affine writes it)\n"
       "  --repeat N                 run N times and print 'median_ms: <value>'\n"
       "  --print-config             print the effective options as YAML (no matching)\n"
       "  --backend NAME             embedded_stereo/cpu (default) or embedded_stereo/fpga\n"
       "  --device DEVICE            FPGA device: model, shm:NAME (fpga_emulator) or uio:/dev/uioN\n"
       "  --fallback NAME            FPGA fallback: embedded_stereo/cpu (default) or none\n"
       "  --device-timeout SECONDS   FPGA: longest wait for a band [1.0]\n"
       "  -h, --help                 this text\n"
       "Options (applied in the order given; booleans take true or false):\n";
  const StereoOptions defaults;
  for (const OptionField& f : optionFields()) {
    std::string flag = "  --" + flagName(f.name) + " VALUE";
    flag.resize(std::max<size_t>(flag.size() + 1, 37), ' ');
    u << flag << f.help << " [" << f.get(defaults) << "]\n";
  }
  u << "Exit status: 0 ok, 1 the run failed (unreadable image, matching error), 2 bad arguments.\n";
  return u.str();
}

int runStereoMatch(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  StereoMatchArguments args;
  const Status parsed = parseArguments(argc, argv, &args);
  if (args.help) {
    out << stereoMatchUsage();
    return kExitOk;
  }
  if (!parsed.ok()) {
    err << "stereo_match: " << parsed.message() << "\n\n" << stereoMatchUsage();
    return kExitBadUsage;
  }
  if (args.print_config) {
    out << toYaml(args.options);
    return kExitOk;
  }

  // An unwritable output is found before the matching, not after.
  if (!args.output.empty()) {
    const Status writable = checkWritableFile(args.output, "output");
    if (!writable.ok()) {
      err << "stereo_match: " << writable.message() << "\n";
      return kExitFailure;
    }
  }
  cv::Mat left, right, left_grey, right_grey, left_buffer, right_buffer;
  PixelEncoding left_encoding, right_encoding;
  for (const Status& s : {readImage(args.left, &left, &left_encoding),
                          readImage(args.right, &right, &right_encoding)}) {
    if (!s.ok()) {
      err << "stereo_match: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  for (const Status& s : {toGrey(left, left_encoding, &left_buffer, &left_grey),
                          toGrey(right, right_encoding, &right_buffer, &right_grey)}) {
    if (!s.ok()) {
      err << "stereo_match: " << s.message() << "\n";
      return kExitFailure;
    }
  }
  // The right image's grey levels through the affine correction (a new image: right_grey may
  // be a header of the decoded input).
  if (!args.affine.empty()) {
    AffineRectifier rectifier;
    cv::Mat rectified;
    Status a = rectifier.configure(args.affine_correction, right_grey.size());
    if (a.ok()) a = rectifier.apply(right_grey, &rectified);
    if (!a.ok()) {
      err << "stereo_match: --affine " << args.affine << ": " << a.message() << "\n";
      return kExitBadUsage;
    }
    right_grey = rectified;
  }

  std::unique_ptr<StereoBackend> backend;
  if (args.backend == "embedded_stereo/fpga") {
    backend.reset(new FpgaBackend);
  } else {
    backend.reset(new CpuBackend);
  }
  ConfidenceFilter filter;
  Status s = backend->initialize(args.backend_settings);
  if (s.ok()) s = filter.setOptions(args.options.confidence);
  if (s.ok()) s = backend->configure(args.options.matcher, filter.evidenceRequest());
  if (!s.ok()) {
    err << "stereo_match: " << s.message() << "\n";
    return kExitBadUsage;
  }

  MatchingEvidence evidence;
  cv::Mat disparity, confidence;
  ConfidenceStatistics statistics;
  std::vector<double> run_ms;
  const int runs = std::max(1, args.repeat);
  // The FPGA backend's compact mode when the disparity is all that is asked and the checks are
  // what the device runs: one word a pixel back, the same disparity.
  FpgaBackend* fpga = args.backend == "embedded_stereo/fpga" ? static_cast<FpgaBackend*>(backend.get()) : nullptr;
  const bool compact = fpga && FpgaBackend::compactFits(args.options.confidence);
  for (int run = 0; run < runs; ++run) {
    const auto start = std::chrono::steady_clock::now();
    if (compact) {
      s = fpga->computeCompact(left_grey, right_grey, args.options.confidence, &disparity, &evidence.backend);
      statistics = ConfidenceStatistics();
      statistics.pixels = disparity.rows * disparity.cols;
      statistics.valid = s.ok() ? cv::countNonZero(disparity == disparity) : 0;  // NaN != NaN
    } else {
      s = backend->compute(left_grey, right_grey, &evidence);
      if (s.ok()) s = filter.apply(evidence, &disparity, &confidence, &statistics);
    }
    const auto end = std::chrono::steady_clock::now();
    if (!s.ok()) {
      err << "stereo_match: " << s.message() << "\n";
      return kExitFailure;
    }
    run_ms.push_back(std::chrono::duration<double, std::milli>(end - start).count());
  }

  out << "image: " << left.cols << "x" << left.rows << "\n";
  if (args.backend == "embedded_stereo/fpga") {
    const BackendStatus status = backend->status();
    out << "backend: " << evidence.backend << "\n";
    for (const auto& kv : status.values) {
      if (kv.first.rfind("modelled", 0) == 0) out << kv.first << ": " << kv.second << "\n";
    }
  } else {
    out << "backend: " << backend->capabilities().name << " (simd " << SadMatcher::simdName() << ")\n";
  }
  out << "valid_fraction: "
      << (statistics.pixels ? static_cast<double>(statistics.valid) / statistics.pixels : 0.0) << "\n";
  if (compact) out << "checks: on the device (compact mode, no counts per check)\n";
  for (const auto& rejection : statistics.rejected) {
    out << "rejected_" << rejection.first << ": " << rejection.second << "\n";
  }
  if (args.repeat > 0) out << "median_ms: " << median(run_ms) << "\n";

  if (!args.output.empty()) {
    int unrepresentable = 0;
    s = writeDisparityFile(args.output, disparity, &unrepresentable);
    if (!s.ok()) {
      err << "stereo_match: " << s.message() << "\n";
      return kExitFailure;
    }
    if (unrepresentable > 0) {
      err << "stereo_match: warning: " << unrepresentable
          << " disparities outside (0, 256) pixels written as invalid (0) in the PNG; use .pfm\n";
    }
    out << "output: " << args.output << "\n";
  }
  return kExitOk;
}

}  // namespace tools
}  // namespace embedded_stereo
