// The affine estimate in lines of text (see affine_estimation.h).
#include <cstdio>
#include <string>

#include "embedded_stereo/core/rectification/affine_estimation.h"

namespace embedded_stereo {
namespace {

std::string format(const char* pattern, double a, double b = 0, double c = 0, double d = 0) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), pattern, a, b, c, d);
  return buffer;
}

}  // namespace

std::string affineEstimateReport(const AffineEstimate& e) {
  const AffineCorrection& c = e.correction;
  std::string text;
  text += format("matches: %.0f plausible, %.0f inliers\n", e.matches, e.inliers);
  text += format("vertical misalignment before: median %.3f px, p95 %.3f px (%.0f inliers)\n",
                 e.before.median, e.before.p95, e.before.points);
  text += format("vertical misalignment after:  median %.3f px, p95 %.3f px\n", e.after.median, e.after.p95);
  text += format("correction: roll %.4f deg, ty %.3f px, tx %.3f px, scale %.5f\n", c.roll_degrees, c.ty,
                 c.tx, c.scale);
  if (e.tx_from_reference) {
    text += format("tx: from the reference disparity (median over %.0f inliers)\n", e.reference_points);
  } else {
    text += "tx: 0, not estimated (rows cannot determine it; give a reference disparity)\n";
  }
  text += format("residual surface after the fit: %.0f matches in %.0f of 64 cells, %.3f px RMS about it",
                 e.surface_points, e.surface_cells, e.surface_sigma);
  text += format(", spread %.3f px over the image\n", e.position_dependence);
  // One line per term: what was measured (its swing across the image) against what (its own
  // standard error, and whether it counts against the options' limits).
  for (const ResidualSurfaceTerm& t : e.position_terms) {
    text += "  " + t.name + std::string(t.name.size() < 12 ? 12 - t.name.size() : 0, ' ');
    text += format(" swing %.3f px, standard error %.3f px: %.1f standard errors", t.swing, t.standard_error,
                   t.significance);
    text += t.counts ? " -> counts\n" : "\n";
  }
  text += "diagnosis: " + e.diagnosis + "\n";
  return text;
}

}  // namespace embedded_stereo
