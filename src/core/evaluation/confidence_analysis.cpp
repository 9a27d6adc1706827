#include "embedded_stereo/core/evaluation/confidence_analysis.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "embedded_stereo/core/evaluation/evaluation_input.h"

namespace embedded_stereo {
namespace {

Status checkPlane(const cv::Mat& plane, const cv::Mat& disparity, int type, const char* name) {
  if (plane.type() != type || plane.size() != disparity.size()) {
    return Status::Error(std::string(name) + " must be " + cv::typeToString(type) +
                         " of the disparity's size");
  }
  return Status::Ok();
}

// (score, error) of every evaluated pixel with a disparity and a finite score.
std::vector<std::pair<float, float>> samples(const cv::Mat& disparity, const cv::Mat& score,
                                             const cv::Mat& ground_truth, const cv::Mat& mask,
                                             int64_t* evaluated) {
  std::vector<std::pair<float, float>> out;
  *evaluated = 0;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const float* s = score.ptr<float>(y);
    const float* g = ground_truth.ptr<float>(y);
    const uchar* m = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if ((m != nullptr && m[x] != 255) || !isKnownGroundTruth(g[x])) continue;
      ++*evaluated;
      if (std::isfinite(d[x]) && std::isfinite(s[x])) out.emplace_back(s[x], std::abs(d[x] - g[x]));
    }
  }
  return out;
}

// Curve of `sorted` (most trusted first; first = score, second = error), ties grouped.
void curveOf(const std::vector<std::pair<float, float>>& sorted, int64_t evaluated,
             double bad_threshold, int points, std::vector<double>* density,
             std::vector<double>* rate) {
  // Cumulative kept and bad counts at the end of each group of equal scores.
  std::vector<std::pair<double, double>> ends{{0.0, 0.0}};
  double bad = 0.0;
  for (size_t i = 0; i < sorted.size(); ++i) {
    if (sorted[i].second > bad_threshold) bad += 1.0;
    if (i + 1 == sorted.size() || sorted[i + 1].first != sorted[i].first) {
      ends.emplace_back(static_cast<double>(i + 1), bad);
    }
  }
  density->clear();
  rate->clear();
  const double total = static_cast<double>(sorted.size());
  size_t group = 1;
  for (int p = 1; p <= points; ++p) {
    const double kept = std::max(1.0, std::round(total * p / points));
    while (group + 1 < ends.size() && ends[group].first < kept) ++group;
    const auto& lo = ends[group - 1];
    const auto& hi = ends[group];
    const double t = hi.first > lo.first ? (kept - lo.first) / (hi.first - lo.first) : 1.0;
    const double expected_bad = lo.second + t * (hi.second - lo.second);
    density->push_back(kept / static_cast<double>(evaluated));
    rate->push_back(expected_bad / kept);
  }
}

double areaOf(const std::vector<double>& density, const std::vector<double>& rate) {
  if (density.empty()) return 0.0;
  double area = density[0] * rate[0];
  for (size_t i = 1; i < density.size(); ++i) {
    area += (density[i] - density[i - 1]) * 0.5 * (rate[i] + rate[i - 1]);
  }
  return area;
}

}  // namespace

Status analyseConfidenceDetection(const cv::Mat& disparity, const cv::Mat& low_confidence,
                                  const cv::Mat& ground_truth, const cv::Mat& mask,
                                  ConfidenceDetection* detection) {
  if (detection == nullptr) return Status::Error("analyseConfidenceDetection: null output");
  Status s = checkEvaluationInput(disparity, ground_truth, mask);
  if (!s.ok()) return s;
  s = checkPlane(low_confidence, disparity, CV_8UC1, "low-confidence mask");
  if (!s.ok()) return s;
  ConfidenceDetection r;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    const uchar* low = low_confidence.ptr<uchar>(y);
    const float* g = ground_truth.ptr<float>(y);
    const uchar* m = mask.empty() ? nullptr : mask.ptr<uchar>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      if ((m != nullptr && m[x] != 255) || !isKnownGroundTruth(g[x])) continue;
      if (!std::isfinite(d[x])) continue;
      ++r.evaluated;
      const int64_t e = errorSixteenths(d[x], g[x]);
      const bool error = e >= 16;
      ThesisErrorTotals& totals = low[x] != 0 ? r.detected : r.missed;
      ++totals.evaluated;
      if (low[x] != 0) ++r.marked;
      if (!error) {
        if (low[x] != 0) ++r.false_errors;
        continue;
      }
      ++totals.count;
      totals.sum += e;
      totals.sum_squares += e * e;
    }
  }
  *detection = r;
  return Status::Ok();
}

Status computeSparsificationCurve(const cv::Mat& disparity, const cv::Mat& confidence,
                                  const cv::Mat& ground_truth, const cv::Mat& mask,
                                  double bad_threshold, int points, SparsificationCurve* curve) {
  if (curve == nullptr) return Status::Error("computeSparsificationCurve: null output");
  Status s = checkEvaluationInput(disparity, ground_truth, mask);
  if (!s.ok()) return s;
  s = checkPlane(confidence, disparity, CV_32FC1, "confidence");
  if (!s.ok()) return s;
  if (points < 2) return Status::Error("sparsification curve needs at least 2 points");
  int64_t evaluated = 0;
  auto kept = samples(disparity, confidence, ground_truth, mask, &evaluated);
  SparsificationCurve c;
  if (kept.empty()) {
    *curve = c;
    return Status::Ok();
  }
  std::stable_sort(kept.begin(), kept.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  curveOf(kept, evaluated, bad_threshold, points, &c.density, &c.error_rate);
  c.area = areaOf(c.density, c.error_rate);
  // Oracle: most trusted = smallest error.
  for (auto& k : kept) k.first = -k.second;
  std::stable_sort(kept.begin(), kept.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> od, orate;
  curveOf(kept, evaluated, bad_threshold, points, &od, &orate);
  c.oracle_area = areaOf(od, orate);
  *curve = c;
  return Status::Ok();
}

Status computeErrorProfile(const cv::Mat& disparity, const cv::Mat& value,
                           const cv::Mat& ground_truth, const cv::Mat& mask, int bins,
                           std::vector<ErrorProfileBin>* profile) {
  if (profile == nullptr) return Status::Error("computeErrorProfile: null output");
  Status s = checkEvaluationInput(disparity, ground_truth, mask);
  if (!s.ok()) return s;
  s = checkPlane(value, disparity, CV_32FC1, "value");
  if (!s.ok()) return s;
  if (bins < 1) return Status::Error("error profile needs at least 1 bin");
  int64_t evaluated = 0;
  auto v = samples(disparity, value, ground_truth, mask, &evaluated);
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  profile->clear();
  const size_t n = v.size();
  for (int b = 0; b < bins && n > 0; ++b) {
    const size_t begin = n * b / bins, end = n * (b + 1) / bins;
    if (end <= begin) continue;
    ErrorProfileBin bin;
    bin.value_low = v[begin].first;
    bin.value_high = v[end - 1].first;
    bin.pixels = static_cast<int64_t>(end - begin);
    double sum = 0.0, bad = 0.0;
    for (size_t i = begin; i < end; ++i) {
      sum += v[i].second;
      if (errorSixteenths(v[i].second, 0.0f) >= 16) bad += 1.0;
    }
    bin.mean_abs_error = sum / bin.pixels;
    bin.bad_rate = bad / bin.pixels;
    profile->push_back(bin);
  }
  return Status::Ok();
}

}  // namespace embedded_stereo
