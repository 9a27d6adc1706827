// The evaluation tool's result tables and their CSV / JSON files.
#pragma once

#include <string>
#include <vector>

#include "embedded_stereo/core/evaluation/confidence_analysis.h"
#include "embedded_stereo/core/evaluation/region_evaluation.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// One scene x configuration x region row (metrics.csv).
struct MetricRow {
  std::string scene, configuration, region;
  RegionEvaluation evaluation;
  double milliseconds = 0.0;  // run time of the configuration on the scene
};

// One scene x configuration x confidence method row (confidence.csv): thesis Tables 6-2/6-3.
struct ConfidenceRow {
  std::string scene, configuration, method;
  ConfidenceDetection detection;  // over the pixels with known ground truth
  ThesisErrorTotals post_fill;    // the map after the method and nearest fill
};

// One sparsification curve (sparsification.csv, one line per point) with its area.
struct SparsificationRow {
  std::string scene, configuration, score;  // score: a confidenceScoreNames() name or "output"
  SparsificationCurve curve;
};

// Mean error against the minimum SAD per window pixel (error_profile.csv).
struct ErrorProfileRow {
  std::string scene, configuration;
  std::vector<ErrorProfileBin> bins;
};

// Plain SAD error against window size (window_sweep.csv, thesis Figure 5-3).
struct WindowSweepRow {
  std::string scene;
  int window_size = 0;
  RegionEvaluation known;   // over every pixel with known ground truth (thesis totals)
  RegionEvaluation nonocc;  // Middlebury nonocc
};

struct EvaluationTables {
  std::vector<MetricRow> metrics;
  std::vector<ConfidenceRow> confidence;
  std::vector<SparsificationRow> sparsification;
  std::vector<ErrorProfileRow> error_profiles;
  std::vector<WindowSweepRow> window_sweep;
};

// Writes metrics.csv, metrics.json, confidence.csv, sparsification.csv, error_profile.csv and
// window_sweep.csv into `directory` (which must exist). Fails naming the file it cannot write.
Status writeEvaluationTables(const EvaluationTables& tables, const std::string& directory);

}  // namespace tools
}  // namespace embedded_stereo
