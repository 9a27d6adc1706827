#include "evaluation/evaluation_tables.h"

#include <fstream>
#include <iomanip>
#include <sstream>

namespace embedded_stereo {
namespace tools {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(8) << v;
  return s.str();
}

// Middlebury + KITTI D1 + thesis columns of one RegionEvaluation.
const char* kRegionColumns =
    "pixels,valid,density,bad_0.5,bad_1,bad_2,bad_valid_0.5,bad_valid_1,bad_valid_2,d1,d1_valid,"
    "mean_abs_error,rms_error,thesis_count,thesis_sum,thesis_sum_squares,thesis_missing";

std::string regionValues(const RegionEvaluation& e) {
  std::ostringstream s;
  const DisparityMetrics& m = e.at_threshold[0];
  s << m.evaluated << "," << m.valid << "," << number(m.density);
  for (const auto& t : e.at_threshold) s << "," << number(t.bad_or_missing_rate);
  for (const auto& t : e.at_threshold) s << "," << number(t.bad_rate);
  s << "," << number(m.d1_or_missing_rate) << "," << number(m.d1_rate);
  s << "," << number(m.mean_abs_error) << "," << number(m.rms_error) << "," << e.thesis.count
    << "," << e.thesis.sum << "," << e.thesis.sum_squares << "," << e.thesis.missing;
  return s.str();
}

std::string jsonString(const std::string& v) {
  std::string out = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string regionJson(const RegionEvaluation& e) {
  std::ostringstream s;
  const DisparityMetrics& m = e.at_threshold[0];
  s << "\"pixels\": " << m.evaluated << ", \"valid\": " << m.valid
    << ", \"density\": " << number(m.density) << ", \"bad\": {";
  for (size_t i = 0; i < e.at_threshold.size(); ++i) {
    s << (i ? ", " : "") << "\"" << number(kBadPixelThresholds[i])
      << "\": " << number(e.at_threshold[i].bad_or_missing_rate);
  }
  s << "}, \"bad_valid\": {";
  for (size_t i = 0; i < e.at_threshold.size(); ++i) {
    s << (i ? ", " : "") << "\"" << number(kBadPixelThresholds[i])
      << "\": " << number(e.at_threshold[i].bad_rate);
  }
  s << "}, \"d1\": " << number(m.d1_or_missing_rate) << ", \"d1_valid\": " << number(m.d1_rate)
    << ", \"mean_abs_error\": " << number(m.mean_abs_error)
    << ", \"rms_error\": " << number(m.rms_error) << ", \"thesis\": {\"count\": " << e.thesis.count
    << ", \"sum\": " << e.thesis.sum << ", \"sum_squares\": " << e.thesis.sum_squares
    << ", \"missing\": " << e.thesis.missing << "}";
  return s.str();
}

Status writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) return Status::Error("cannot write " + path);
  return Status::Ok();
}

std::string totals(const ThesisErrorTotals& t) {
  return std::to_string(t.count) + "," + std::to_string(t.sum) + "," + std::to_string(t.sum_squares);
}

}  // namespace

Status writeEvaluationTables(const EvaluationTables& tables, const std::string& directory) {
  std::ostringstream csv, json;
  csv << "scene,configuration,region," << kRegionColumns << ",milliseconds\n";
  json << "{\n  \"bad_definition\": \"bad: |d - gt| > threshold px or missing (Middlebury v2); "
          "bad_valid: among valid pixels; d1: |d - gt| > 3 px and > 5 % of gt, or missing "
          "(KITTI 2015 D1); d1_valid: D1 among valid pixels; thesis: count of |d - gt| >= 1 px, "
          "sum and sum of squares of round(16 |d - gt|) over those\",\n  \"metrics\": [\n";
  for (size_t i = 0; i < tables.metrics.size(); ++i) {
    const MetricRow& r = tables.metrics[i];
    csv << r.scene << "," << r.configuration << "," << r.region << ","
        << regionValues(r.evaluation) << "," << number(r.milliseconds) << "\n";
    json << "    {\"scene\": " << jsonString(r.scene)
         << ", \"configuration\": " << jsonString(r.configuration)
         << ", \"region\": " << jsonString(r.region) << ", " << regionJson(r.evaluation)
         << ", \"milliseconds\": " << number(r.milliseconds) << "}"
         << (i + 1 < tables.metrics.size() ? ",\n" : "\n");
  }
  json << "  ],\n  \"confidence\": [\n";
  std::ostringstream conf;
  conf << "scene,configuration,method,evaluated,marked,false_errors,detected_count,detected_sum,"
          "detected_sum_squares,post_fill_count,post_fill_sum,post_fill_sum_squares\n";
  for (size_t i = 0; i < tables.confidence.size(); ++i) {
    const ConfidenceRow& r = tables.confidence[i];
    conf << r.scene << "," << r.configuration << "," << r.method << "," << r.detection.evaluated
         << "," << r.detection.marked << "," << r.detection.false_errors << ","
         << totals(r.detection.detected) << "," << totals(r.post_fill) << "\n";
    json << "    {\"scene\": " << jsonString(r.scene)
         << ", \"configuration\": " << jsonString(r.configuration)
         << ", \"method\": " << jsonString(r.method) << ", \"marked\": " << r.detection.marked
         << ", \"false_errors\": " << r.detection.false_errors
         << ", \"detected\": {\"count\": " << r.detection.detected.count
         << ", \"sum\": " << r.detection.detected.sum
         << ", \"sum_squares\": " << r.detection.detected.sum_squares
         << "}, \"post_fill_nearest\": {\"count\": " << r.post_fill.count
         << ", \"sum\": " << r.post_fill.sum << ", \"sum_squares\": " << r.post_fill.sum_squares
         << "}}" << (i + 1 < tables.confidence.size() ? ",\n" : "\n");
  }
  json << "  ],\n  \"sparsification\": [\n";
  std::ostringstream sparse;
  sparse << "scene,configuration,score,area,oracle_area,density,error_rate\n";
  for (size_t i = 0; i < tables.sparsification.size(); ++i) {
    const SparsificationRow& r = tables.sparsification[i];
    for (size_t p = 0; p < r.curve.density.size(); ++p) {
      sparse << r.scene << "," << r.configuration << "," << r.score << "," << number(r.curve.area)
             << "," << number(r.curve.oracle_area) << "," << number(r.curve.density[p]) << ","
             << number(r.curve.error_rate[p]) << "\n";
    }
    json << "    {\"scene\": " << jsonString(r.scene)
         << ", \"configuration\": " << jsonString(r.configuration)
         << ", \"score\": " << jsonString(r.score) << ", \"area\": " << number(r.curve.area)
         << ", \"oracle_area\": " << number(r.curve.oracle_area) << ", \"final_density\": "
         << number(r.curve.density.empty() ? 0.0 : r.curve.density.back()) << "}"
         << (i + 1 < tables.sparsification.size() ? ",\n" : "\n");
  }
  json << "  ]\n}\n";
  std::ostringstream profile;
  profile << "scene,configuration,cost_low,cost_high,pixels,mean_abs_error,bad_rate\n";
  for (const ErrorProfileRow& r : tables.error_profiles) {
    for (const ErrorProfileBin& b : r.bins) {
      profile << r.scene << "," << r.configuration << "," << number(b.value_low) << ","
              << number(b.value_high) << "," << b.pixels << "," << number(b.mean_abs_error) << ","
              << number(b.bad_rate) << "\n";
    }
  }
  std::ostringstream sweep;
  sweep << "scene,window_size,region," << kRegionColumns << "\n";
  for (const WindowSweepRow& r : tables.window_sweep) {
    sweep << r.scene << "," << r.window_size << ",known," << regionValues(r.known) << "\n";
    sweep << r.scene << "," << r.window_size << ",nonocc," << regionValues(r.nonocc) << "\n";
  }
  const std::pair<const char*, std::string> files[] = {
      {"metrics.csv", csv.str()},           {"metrics.json", json.str()},
      {"confidence.csv", conf.str()},       {"sparsification.csv", sparse.str()},
      {"error_profile.csv", profile.str()}, {"window_sweep.csv", sweep.str()}};
  for (const auto& [name, text] : files) {
    const Status s = writeFile(directory + "/" + name, text);
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
