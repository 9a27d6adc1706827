// Thesis Tables 5-1, 5-2, 6-1, 6-2 and 6-3 recomputed on Tsukuba with the package's core,
// side by side with the thesis's numbers (docs/thesis_reproduction.md).
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "embedded_stereo/core/evaluation/thesis_error_totals.h"
#include "evaluation/scene_evaluation.h"

namespace embedded_stereo {
namespace tools {

// One compared line of a table: ours against the thesis (Count, Sum, Sum of Squares; a
// thesis value < 0 means the thesis gives none).
struct ThesisComparison {
  std::string table;   // "5-1", "5-2", "6-1", "6-2", "6-3"
  std::string label;   // row label as in the thesis
  int64_t ours[3] = {0, 0, 0};
  int64_t thesis[3] = {-1, -1, -1};
  int64_t ours_extra = -1, thesis_extra = -1;  // Table 6-2 false errors; 6-1 area size
};

// Computes every compared line on a prepared Tsukuba scene (search 0..20, plain WTA SAD).
Status computeThesisComparisons(const PreparedScene& tsukuba, std::vector<ThesisComparison>* rows);

// Writes the markdown document (tables, ratios, and the notes that explain differences over 2 %).
Status writeThesisReproduction(const std::string& path, const PreparedScene& tsukuba,
                               const std::vector<ThesisComparison>& rows);

}  // namespace tools
}  // namespace embedded_stereo
