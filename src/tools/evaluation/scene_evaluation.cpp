#include "evaluation/scene_evaluation.h"

#include <sys/stat.h>

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

#include "embedded_stereo/core/confidence/confidence_methods.h"
#include "embedded_stereo/core/evaluation/confidence_scores.h"
#include "embedded_stereo/core/evaluation/evaluation_input.h"
#include "evaluation/evaluation_images.h"

namespace embedded_stereo {
namespace tools {
namespace {

// |d - gt| where both exist, NaN elsewhere.
cv::Mat absoluteError(const cv::Mat& disparity, const cv::Mat& gt) {
  cv::Mat e(disparity.size(), CV_32FC1);
  for (int y = 0; y < e.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* g = gt.ptr<float>(y);
    float* o = e.ptr<float>(y);
    for (int x = 0; x < e.cols; ++x) {
      o[x] = isKnownGroundTruth(g[x]) && std::isfinite(d[x]) ? std::abs(d[x] - g[x])
                                                            : std::nanf("");
    }
  }
  return e;
}

cv::Mat groundTruthValues(const cv::Mat& gt) {
  cv::Mat v = gt.clone();
  v.setTo(std::nanf(""), ~knownGroundTruthMask(gt));
  return v;
}

// Pixels with a disparity in `before` and none in `after`.
cv::Mat rejectedMask(const cv::Mat& before, const cv::Mat& after) {
  cv::Mat m = cv::Mat::zeros(before.size(), CV_8UC1);
  for (int y = 0; y < m.rows; ++y) {
    const float* b = before.ptr<float>(y);
    const float* a = after.ptr<float>(y);
    uchar* o = m.ptr<uchar>(y);
    for (int x = 0; x < m.cols; ++x) o[x] = std::isfinite(b[x]) && !std::isfinite(a[x]) ? 255 : 0;
  }
  return m;
}

std::string percent(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 100.0 * v;
  return s.str();
}

Status writeImages(const PreparedScene& s, const std::string& config, const EvaluationRun& run,
                   const SceneOutputOptions& out, ReportScene* report) {
  const std::string stem = s.scene.name + "_" + config;
  const double max_d = std::max(1.0, s.scene.max_disparity * 1.1);
  const std::pair<std::string, cv::Mat> images[] = {
      {"disparity", disparityColourImage(run.disparity, max_d)},
      {"error", errorColourImage(run.disparity, s.scene.ground_truth)},
      {"confidence", confidenceImage(run.confidence, run.filled)}};
  const cv::Mat values[] = {run.disparity, absoluteError(run.disparity, s.scene.ground_truth),
                            run.confidence};
  const char* units[] = {"px", "px", ""};
  for (int i = 0; i < 3; ++i) {
    const std::string file = "images/" + stem + "_" + images[i].first + ".png";
    if (out.images) {
      const Status st = writePng(out.directory + "/" + file, images[i].second);
      if (!st.ok()) return st;
    }
    report->maps.push_back({config + " " + images[i].first, file, values[i], units[i]});
  }
  if (out.ply) {
    const double focal = out.ply_focal > 0 ? out.ply_focal : s.scene.left.cols;
    const Status st = writePointCloudPly(out.directory + "/ply/" + stem + ".ply", run.disparity,
                                         s.scene.left.depth() == CV_8U ? s.scene.left : s.left_grey,
                                         focal, out.ply_baseline);
    if (!st.ok()) return st;
  }
  return Status::Ok();
}

void addSparsification(const PreparedScene& s, const std::string& config, const std::string& score,
                       const cv::Mat& disparity, const cv::Mat& confidence,
                       EvaluationTables* tables) {
  SparsificationRow row{s.scene.name, config, score, {}};
  if (computeSparsificationCurve(disparity, confidence, s.scene.ground_truth, s.region("nonocc"),
                                 1.0, 20, &row.curve)
          .ok()) {
    tables->sparsification.push_back(row);
  }
}

// The configuration's parameters for a method it enables; the thesis's (Table 6-2) for the
// thesis methods it leaves off, so that the analysis always says something.
ConfidenceOptions methodParameters(const ConfidenceOptions& config, const std::string& method) {
  ConfidenceOptions o = config;
  if (method == "cost_threshold" && !config.cost_threshold_check) {
    o.cost_low = 128.0 / 49.0;
    o.cost_high = 750.0 / 49.0;
  } else if (method == "multi_window" && !config.multi_window_check) {
    o.multi_window_max_diff = 0;
  } else if (method == "second_best" && !config.second_best_check) {
    o.second_best_max_distance = 2;
  } else if (method == "left_right" && !config.left_right_check) {
    o.left_right_max_diff = 0;
  }
  return o;
}

}  // namespace

const cv::Mat& PreparedScene::region(const std::string& name) const {
  static const cv::Mat none;
  for (const auto& r : region_masks) {
    if (r.first == name) return r.second;
  }
  return none;
}

Status prepareScene(EvaluationScene scene, PreparedScene* p) {
  p->scene = std::move(scene);
  Status s = sceneGrey(p->scene.left, &p->left_grey);
  if (s.ok()) s = sceneGrey(p->scene.right, &p->right_grey);
  if (!s.ok()) return Status::Error("scene '" + p->scene.name + "': " + s.message());
  p->disparity_range = sceneDisparityRange(p->scene);
  const EvaluationScene& sc = p->scene;
  p->regions = makeDifficultyRegions(p->left_grey, sc.ground_truth, sc.right_ground_truth,
                                     sc.nonocc, sc.all, sc.disc, sc.textureless);
  const cv::Mat known = knownGroundTruthMask(sc.ground_truth);
  const cv::Mat nonocc = sc.nonocc.empty() ? cv::Mat(known & ~p->regions.occluded) : cv::Mat(sc.nonocc == 255);
  const cv::Mat all = sc.all.empty() ? known : cv::Mat(sc.all == 255);
  p->region_masks = {{"known", known}, {"nonocc", nonocc}, {"all", all}};
  if (!sc.disc.empty()) p->region_masks.push_back({"disc", sc.disc == 255});
  p->region_masks.push_back({"discontinuities", p->regions.discontinuities});
  p->region_masks.push_back({"textureless", p->regions.textureless});
  p->region_masks.push_back({"occluded", p->regions.occluded});
  p->region_masks.push_back({"combined", p->regions.combined});
  return Status::Ok();
}

Status analyseConfidenceMethod(const PreparedScene& scene, const EvaluationRun& run,
                               const ConfidenceOptions& method_options, ConfidenceRow* row) {
  ConfidenceOptions o = method_options;
  o.fill = FillStrategy::kInvalidate;
  cv::Mat kept, confidence;
  Status s = applyConfidence(o, run.evidence, &kept, &confidence, nullptr);
  if (!s.ok()) return s;
  const cv::Mat& known = scene.region("known");
  s = analyseConfidenceDetection(run.raw_disparity, rejectedMask(run.raw_disparity, kept),
                                 scene.scene.ground_truth, known, &row->detection);
  if (!s.ok()) return s;
  o.fill = FillStrategy::kNearest;
  cv::Mat filled;
  s = applyConfidence(o, run.evidence, &filled, &confidence, nullptr);
  if (!s.ok()) return s;
  return computeThesisErrorTotals(filled, scene.scene.ground_truth, known, &row->post_fill);
}

Status evaluateScene(const PreparedScene& s, const std::vector<EvaluationConfiguration>& configurations,
                     const SceneOutputOptions& out, EvaluationTables* tables, ReportScene* report,
                     std::ostream& log) {
  ::mkdir((out.directory + "/images").c_str(), 0755);
  if (out.ply) ::mkdir((out.directory + "/ply").c_str(), 0755);
  report->name = s.scene.name;
  const std::string left_file = "images/" + s.scene.name + "_left.png";
  const std::string gt_file = "images/" + s.scene.name + "_gt.png";
  if (out.images) {
    Status st = writePng(out.directory + "/" + left_file, s.scene.left);
    if (st.ok()) st = writePng(out.directory + "/" + gt_file,
                               disparityColourImage(groundTruthValues(s.scene.ground_truth),
                                                    std::max(1.0, s.scene.max_disparity * 1.1)));
    if (!st.ok()) return st;
  }
  cv::Mat left_values;
  s.left_grey.convertTo(left_values, CV_32F);
  report->maps.push_back({"left grey", left_file, left_values, ""});
  report->maps.push_back({"ground truth", gt_file, groundTruthValues(s.scene.ground_truth), "px"});
  std::ostringstream summary;
  summary << "<table><tr><th>configuration</th><th>density nonocc %</th><th>bad&gt;1 nonocc %"
             "</th><th>bad&gt;1 among valid nonocc %</th><th>bad&gt;1 all %</th><th>bad&gt;1 disc %"
             "</th><th>D1 nonocc %</th><th>D1 among valid nonocc %</th><th>D1 all %</th>"
             "<th>thesis count</th><th>ms</th></tr>\n";
  int succeeded = 0;
  for (const EvaluationConfiguration& c : configurations) {
    EvaluationRun run;
    Status st = runConfiguration(c, s.left_grey, s.right_grey, s.disparity_range, &run);
    if (!st.ok()) {
      log << "  " << s.scene.name << " / " << c.name << ": skipped: " << st.message() << "\n";
      continue;
    }
    ++succeeded;
    for (const auto& [region, mask] : s.region_masks) {
      MetricRow row{s.scene.name, c.name, region, {}, run.milliseconds};
      st = evaluateRegion(run.disparity, s.scene.ground_truth, mask, &row.evaluation);
      if (!st.ok()) return st;
      tables->metrics.push_back(row);
    }
    const auto& rows = tables->metrics;
    const auto find = [&](const std::string& region) -> const RegionEvaluation* {
      for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
        if (it->configuration == c.name && it->scene == s.scene.name && it->region == region) return &it->evaluation;
      }
      return nullptr;
    };
    const RegionEvaluation* nonocc = find("nonocc");
    const RegionEvaluation* all = find("all");
    const RegionEvaluation* disc = find("disc") ? find("disc") : find("discontinuities");
    summary << "<tr><td>" << c.name << "</td><td>" << percent(nonocc->density()) << "</td><td>"
            << percent(nonocc->at(1.0).bad_or_missing_rate) << "</td><td>"
            << percent(nonocc->at(1.0).bad_rate) << "</td><td>"
            << percent(all->at(1.0).bad_or_missing_rate) << "</td><td>"
            << percent(disc->at(1.0).bad_or_missing_rate) << "</td><td>"
            << percent(nonocc->at(1.0).d1_or_missing_rate) << "</td><td>"
            << percent(nonocc->at(1.0).d1_rate) << "</td><td>"
            << percent(all->at(1.0).d1_or_missing_rate) << "</td><td>"
            << find("known")->thesis.count << "</td><td>" << std::fixed << std::setprecision(1)
            << run.milliseconds << "</td></tr>\n";
    log << "  " << s.scene.name << " / " << c.name << ": bad>1 nonocc "
        << percent(nonocc->at(1.0).bad_or_missing_rate) << " % (valid: "
        << percent(nonocc->at(1.0).bad_rate) << " %, density " << percent(nonocc->density())
        << " %), D1 nonocc " << percent(nonocc->at(1.0).d1_or_missing_rate) << " % (valid: "
        << percent(nonocc->at(1.0).d1_rate) << " %), thesis count " << find("known")->thesis.count << "\n";
    st = writeImages(s, c.name, run, out, report);
    if (!st.ok()) return st;
    addSparsification(s, c.name, "output", run.disparity, run.confidence, tables);
    if (c.kind != MatcherKind::kEmbeddedStereo) continue;
    for (const std::string& score : confidenceScoreNames()) {
      cv::Mat value;
      if (computeConfidenceScore(run.evidence, score, &value).ok()) {
        addSparsification(s, c.name, score, run.raw_disparity, value, tables);
      }
    }
    cv::Mat cost;
    if (computeConfidenceScore(run.evidence, "cost", &cost).ok()) {
      ErrorProfileRow profile{s.scene.name, c.name, {}};
      cv::Mat mean_cost = -cost;
      if (computeErrorProfile(run.raw_disparity, mean_cost, s.scene.ground_truth,
                              s.region("known"), 50, &profile.bins).ok()) {
        tables->error_profiles.push_back(profile);
      }
    }
    for (const std::string& method : confidenceMethodNames()) {
      ConfidenceOptions only;
      if (!onlyMethod(method, methodParameters(c.options.confidence, method), &only).ok()) continue;
      ConfidenceRow row{s.scene.name, c.name, method, {}, {}};
      if (analyseConfidenceMethod(s, run, only, &row).ok()) tables->confidence.push_back(row);
    }
  }
  summary << "</table>";
  report->summary_html = summary.str();
  if (out.window_sweep) {
    for (int w = 3; w <= 21; w += 2) {
      EvaluationConfiguration plain;
      plain.name = "sad_plain";
      setRawMatching(&plain.options);
      plain.options.matcher.window_size = w;
      EvaluationRun run;
      if (!runConfiguration(plain, s.left_grey, s.right_grey, s.disparity_range, &run).ok()) continue;
      WindowSweepRow row{s.scene.name, w, {}, {}};
      evaluateRegion(run.disparity, s.scene.ground_truth, s.region("known"), &row.known);
      evaluateRegion(run.disparity, s.scene.ground_truth, s.region("nonocc"), &row.nonocc);
      tables->window_sweep.push_back(row);
    }
  }
  if (succeeded == 0) return Status::Error("no configuration ran on scene '" + s.scene.name + "'");
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
