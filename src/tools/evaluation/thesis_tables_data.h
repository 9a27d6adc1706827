// The numbers of thesis Tables 5-1, 5-2, 6-1, 6-2 and 6-3 (Tsukuba) and the parameters of the
// thesis's confidence methods, for the reproduction document.
#pragma once

#include <cstdint>
#include <string>

#include "embedded_stereo/core/confidence_options.h"

namespace embedded_stereo {
namespace tools {

// One thesis row: Count, Sum, Sum of Squares (sixteenths of a pixel) and the extra column
// (Table 6-1: area size; Table 6-2: false errors; -1 elsewhere).
struct ThesisRow {
  const char* label;
  int64_t values[3];
  int64_t extra;
};

extern const ThesisRow kThesisTable51[3];   // prefilter none, LoG, Gaussian (7x7)
extern const ThesisRow kThesisTable52[10];  // windows 3x3 .. 21x21
extern const ThesisRow kThesisTable61[5];   // discontinuities, textureless, occluded, combined, entire
extern const ThesisRow kThesisTable62[5];   // errors detected (extra: false errors)
extern const ThesisRow kThesisTable63[5];   // post-fill nearest

// The confidence methods of Tables 6-2 / 6-3 in row order, by confidenceMethodNames() name.
struct ThesisMethod {
  const char* method;
  const char* parameters;  // as the thesis writes them, and how they map to our options
};
extern const ThesisMethod kThesisMethods[5];

// Sets the options of method row `index` (0..4) to the thesis's parameters.
void setThesisMethodParameters(int index, ConfidenceOptions* options);

// Title of table "5-1" ... "6-3".
std::string thesisTableTitle(const std::string& table);

// Fixed text of the document: the preamble (how it was made) and the notes explaining the
// differences.
extern const char* kThesisPreamble;
extern const char* kThesisNotes;

}  // namespace tools
}  // namespace embedded_stereo
