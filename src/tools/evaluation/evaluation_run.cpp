#include "evaluation/evaluation_run.h"

#include <chrono>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/evaluation/stereo_bm_anchor.h"
#include "embedded_stereo/core/evaluation/stereo_sgbm_anchor.h"

namespace embedded_stereo {
namespace tools {
namespace {

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

void anchorPlanes(EvaluationRun* run) {
  run->confidence.create(run->disparity.size(), CV_32FC1);
  for (int y = 0; y < run->disparity.rows; ++y) {
    const float* d = run->disparity.ptr<float>(y);
    float* c = run->confidence.ptr<float>(y);
    for (int x = 0; x < run->disparity.cols; ++x) c[x] = std::isfinite(d[x]) ? 1.0f : 0.0f;
  }
  run->filled = cv::Mat::zeros(run->disparity.size(), CV_8UC1);
  run->raw_disparity.release();
}

}  // namespace

std::vector<EvaluationConfiguration> builtInConfigurations() {
  std::vector<EvaluationConfiguration> list;
  EvaluationConfiguration c;
  c.name = "sad7_plain";
  setRawMatching(&c.options);
  c.options.matcher.window_size = 7;
  list.push_back(c);

  c = EvaluationConfiguration();
  c.name = "defaults";  // MatcherOptions / ConfidenceOptions defaults
  list.push_back(c);

  c = EvaluationConfiguration();
  c.name = "sad7_minwindow_nearest";  // thesis Table 6-3's best: minimum window + nearest
  setRawMatching(&c.options);
  c.options.matcher.window_size = 7;
  c.options.confidence.cost_threshold_check = true;
  c.options.confidence.cost_low = 128.0 / 49.0;
  c.options.confidence.cost_high = 750.0 / 49.0;
  c.options.confidence.fill = FillStrategy::kNearest;
  list.push_back(c);

  c = EvaluationConfiguration();
  c.name = "opencv_bm";
  c.kind = MatcherKind::kOpenCvBm;
  list.push_back(c);
  c.name = "opencv_sgbm";
  c.kind = MatcherKind::kOpenCvSgbm;
  list.push_back(c);
  return list;
}

Status loadConfigurationFile(const std::string& path, EvaluationConfiguration* configuration) {
  EvaluationConfiguration c;
  std::string name = path.substr(path.find_last_of('/') + 1);
  c.name = name.substr(0, name.find_last_of('.'));
  if (c.name == "opencv_bm" || c.name == "opencv_sgbm") {
    return Status::Error("preset name '" + c.name + "' is reserved for the anchors");
  }
  const Status s = loadOptionsYamlFile(path, &c.options);
  if (!s.ok()) return s;
  // The preset keeps its own range only if it names one.
  StereoOptions probe_a, probe_b;
  probe_b.matcher.disparity_range = probe_a.matcher.disparity_range + 1;
  probe_b.matcher.min_disparity = probe_a.matcher.min_disparity + 1;
  loadOptionsYamlFile(path, &probe_a);
  loadOptionsYamlFile(path, &probe_b);
  c.scene_disparity_range = probe_a.matcher.disparity_range != probe_b.matcher.disparity_range &&
                            probe_a.matcher.min_disparity != probe_b.matcher.min_disparity;
  *configuration = c;
  return Status::Ok();
}

Status applyConfidence(const ConfidenceOptions& options, const MatchingEvidence& evidence,
                       cv::Mat* disparity, cv::Mat* confidence, cv::Mat* filled) {
  ConfidenceFilter filter;
  Status s = filter.setOptions(options);
  if (!s.ok()) return s;
  ConfidenceStatistics statistics;
  s = filter.apply(evidence, disparity, confidence, &statistics);
  if (!s.ok()) return s;
  if (filled != nullptr) filter.filledMask().copyTo(*filled);
  return Status::Ok();
}

Status runConfiguration(const EvaluationConfiguration& configuration, const cv::Mat& left_grey,
                        const cv::Mat& right_grey, int scene_range, EvaluationRun* run) {
  const auto start = std::chrono::steady_clock::now();
  if (configuration.kind == MatcherKind::kRecorded) {
    const cv::Mat& d = configuration.recorded_disparity;
    if (d.type() != CV_32FC1 || d.size() != left_grey.size()) {
      return Status::Error("recorded disparity '" + configuration.name +
                           "' is not a CV_32FC1 map of the scene's size");
    }
    d.copyTo(run->disparity);
    run->milliseconds = 0.0;
    anchorPlanes(run);
    return Status::Ok();
  }
  if (configuration.kind == MatcherKind::kOpenCvBm) {
    StereoBmAnchor bm;
    StereoBmOptions o;
    o.disparity_range = std::max(o.disparity_range, anchorDisparityRange(scene_range));
    Status s = bm.setOptions(o);
    if (s.ok()) s = bm.compute(left_grey, right_grey, &run->disparity);
    if (!s.ok()) return s;
    run->milliseconds = millisecondsSince(start);
    anchorPlanes(run);
    return Status::Ok();
  }
  if (configuration.kind == MatcherKind::kOpenCvSgbm) {
    StereoSgbmAnchor sgbm;
    StereoSgbmOptions o;  // the issue fixes everything but the range: the scene's, rounded up
    o.disparity_range = anchorDisparityRange(scene_range);
    Status s = sgbm.setOptions(o);
    if (s.ok()) s = sgbm.compute(left_grey, right_grey, &run->disparity);
    if (!s.ok()) return s;
    run->milliseconds = millisecondsSince(start);
    anchorPlanes(run);
    return Status::Ok();
  }
  StereoOptions options = configuration.options;
  if (configuration.scene_disparity_range) {
    options.matcher.min_disparity = 0;
    options.matcher.disparity_range = scene_range;
  }
  Status s = validate(options);
  if (!s.ok()) return Status::Error("configuration '" + configuration.name + "': " + s.message());
  ConfidenceFilter filter;
  s = filter.setOptions(options.confidence);
  if (!s.ok()) return s;
  // Every optional plane the options can give, so that each confidence method they allow can
  // be analysed on this evidence (census and semi-global presets at window 1 give neither).
  EvidenceRequest request = filter.evidenceRequest();
  const EvidenceRequest possible = possibleEvidence(options.matcher);
  request.texture = request.texture || possible.texture;
  request.small_window = request.small_window || possible.small_window;
  CpuBackend backend;
  s = backend.configure(options.matcher, request);
  if (!s.ok()) return Status::Error("configuration '" + configuration.name + "': " + s.message());
  s = backend.compute(left_grey, right_grey, &run->evidence);
  if (s.ok()) s = filter.apply(run->evidence, &run->disparity, &run->confidence, &run->statistics);
  if (!s.ok()) return Status::Error("configuration '" + configuration.name + "': " + s.message());
  run->milliseconds = millisecondsSince(start);
  filter.filledMask().copyTo(run->filled);
  run->evidence.toFloatDisparity(&run->raw_disparity);
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
