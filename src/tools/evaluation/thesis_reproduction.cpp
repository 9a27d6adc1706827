#include "evaluation/thesis_reproduction.h"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "embedded_stereo/core/confidence/confidence_methods.h"
#include "embedded_stereo/core/evaluation/difficulty_regions.h"
#include "evaluation/thesis_tables_data.h"

namespace embedded_stereo {
namespace tools {
namespace {

constexpr int kThesisRange = 21;  // "search width 20": disparities 0..20

EvaluationConfiguration plainSad(int window, Prefilter prefilter) {
  EvaluationConfiguration c;
  c.name = "plain";
  setRawMatching(&c.options);
  c.options.matcher.window_size = window;
  c.options.matcher.prefilter = prefilter;
  return c;
}

Status totalsOf(const PreparedScene& s, int window, Prefilter prefilter, const cv::Mat& mask,
                ThesisErrorTotals* totals, EvaluationRun* run_out = nullptr) {
  EvaluationRun run;
  Status st = runConfiguration(plainSad(window, prefilter), s.left_grey, s.right_grey,
                               kThesisRange, &run);
  if (!st.ok()) return st;
  st = computeThesisErrorTotals(run.disparity, s.scene.ground_truth, mask, totals);
  if (run_out != nullptr) *run_out = std::move(run);
  return st;
}

ThesisComparison compare(const std::string& table, const ThesisRow& thesis,
                         const ThesisErrorTotals& ours) {
  ThesisComparison c;
  c.table = table;
  c.label = thesis.label;
  c.ours[0] = ours.count;
  c.ours[1] = ours.sum;
  c.ours[2] = ours.sum_squares;
  for (int i = 0; i < 3; ++i) c.thesis[i] = thesis.values[i];
  c.thesis_extra = thesis.extra;
  return c;
}

std::string ratio(int64_t ours, int64_t thesis) {
  if (thesis <= 0) return "–";
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << static_cast<double>(ours) / thesis;
  return s.str();
}

bool within2Percent(int64_t ours, int64_t thesis) {
  return thesis > 0 && std::abs(static_cast<double>(ours) / thesis - 1.0) <= 0.02;
}

}  // namespace

Status computeThesisComparisons(const PreparedScene& s, std::vector<ThesisComparison>* rows) {
  rows->clear();
  const cv::Mat& known = s.region("known");
  ThesisErrorTotals t;
  const Prefilter prefilters[] = {Prefilter::kNone, Prefilter::kLoG, Prefilter::kGaussian};
  for (int i = 0; i < 3; ++i) {
    Status st = totalsOf(s, 7, prefilters[i], known, &t);
    if (!st.ok()) return st;
    rows->push_back(compare("5-1", kThesisTable51[i], t));
  }
  for (int i = 0; i < 10; ++i) {
    Status st = totalsOf(s, 3 + 2 * i, Prefilter::kNone, known, &t);
    if (!st.ok()) return st;
    rows->push_back(compare("5-2", kThesisTable52[i], t));
  }
  EvaluationRun run;
  Status st = totalsOf(s, 7, Prefilter::kNone, known, &t, &run);
  if (!st.ok()) return st;
  const cv::Mat* regions[] = {&s.regions.discontinuities, &s.regions.textureless,
                              &s.regions.occluded, &s.regions.combined, &known};
  for (int i = 0; i < 5; ++i) {
    st = computeThesisErrorTotals(run.disparity, s.scene.ground_truth, *regions[i], &t);
    if (!st.ok()) return st;
    ThesisComparison c = compare("6-1", kThesisTable61[i], t);
    c.ours_extra = cv::countNonZero(*regions[i]);
    rows->push_back(c);
  }
  // Variants that show where the thesis's region sizes come from (see the notes).
  cv::Mat textureless16, computed_disc;
  computeTexturelessRegion(s.left_grey, 3, 16.0, &textureless16);
  textureless16 &= known;
  computeDiscontinuityRegion(s.scene.ground_truth, 2.0, 9, &computed_disc);
  const std::pair<const char*, cv::Mat> variants[] = {
      {"Textureless, variant: mean squared gradient < 16", textureless16},
      {"Depth Discontinuities, variant: computed from gt (jump > 2, 9x9)", computed_disc},
      {"Combined, variant: the two variants + occluded",
       cv::Mat(textureless16 | computed_disc | s.regions.occluded)}};
  const int thesis_row[] = {1, 0, 3};
  for (int i = 0; i < 3; ++i) {
    st = computeThesisErrorTotals(run.disparity, s.scene.ground_truth, variants[i].second, &t);
    if (!st.ok()) return st;
    ThesisComparison c = compare("6-1", kThesisTable61[thesis_row[i]], t);
    c.label = variants[i].first;
    c.ours_extra = cv::countNonZero(variants[i].second);
    rows->push_back(c);
  }
  std::vector<ThesisComparison> post_fill;
  for (int i = 0; i < 5; ++i) {
    ConfidenceOptions base;
    setThesisMethodParameters(i, &base);
    ConfidenceOptions only;
    st = onlyMethod(kThesisMethods[i].method, base, &only);
    if (!st.ok()) return st;
    ConfidenceRow row;
    st = analyseConfidenceMethod(s, run, only, &row);
    if (!st.ok()) return st;
    ThesisComparison detected = compare("6-2", kThesisTable62[i], row.detection.detected);
    detected.ours_extra = row.detection.false_errors;
    rows->push_back(detected);
    post_fill.push_back(compare("6-3", kThesisTable63[i], row.post_fill));
  }
  rows->insert(rows->end(), post_fill.begin(), post_fill.end());
  return Status::Ok();
}

Status writeThesisReproduction(const std::string& path, const PreparedScene& s,
                               const std::vector<ThesisComparison>& rows) {
  std::ostringstream md;
  md << kThesisPreamble;
  int outside = 0;
  std::string current;
  for (const ThesisComparison& r : rows) {
    if (r.table != current) {
      current = r.table;
      md << "\n### " << thesisTableTitle(current) << "\n\n";
      const std::string extra = current == "6-1" ? " | area ours | area thesis"
                                : current == "6-2" ? " | false errors ours | thesis | ratio" : "";
      md << "| row" << extra << " | Count ours | thesis | ratio | Sum ours | thesis | ratio | "
            "Sum of Squares ours | thesis | ratio | Count within 2 % |\n|---";
      const int extra_columns = current == "6-1" ? 2 : current == "6-2" ? 3 : 0;
      for (int i = 0; i < extra_columns + 10; ++i) md << "|---";
      md << "|\n";
    }
    md << "| " << r.label;
    if (current == "6-1") md << " | " << r.ours_extra << " | " << r.thesis_extra;
    if (current == "6-2") {
      md << " | " << r.ours_extra << " | " << r.thesis_extra << " | "
         << ratio(r.ours_extra, r.thesis_extra);
    }
    for (int i = 0; i < 3; ++i) {
      md << " | " << r.ours[i] << " | " << r.thesis[i] << " | " << ratio(r.ours[i], r.thesis[i]);
    }
    const bool ok = within2Percent(r.ours[0], r.thesis[0]);
    if (!ok) ++outside;
    md << " | " << (ok ? "yes" : "**no**, see notes") << " |\n";
  }
  md << "\n" << outside << " of " << rows.size()
     << " compared counts differ from the thesis's by more than 2 %.\n\n"
     << "Regions used for Table 6-1 on " << s.scene.name << ": discontinuities from "
     << s.regions.discontinuities_source << ", textureless " << s.regions.textureless_source
     << ", occluded " << s.regions.occluded_source << ".\n"
     << kThesisNotes;
  std::ofstream out(path);
  out << md.str();
  if (!out) return Status::Error("cannot write " + path);
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
