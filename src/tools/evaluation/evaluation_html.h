// The evaluation tool's HTML report: every map of a scene side by side with a synchronized
// cursor (the thesis's "global cursor"): pointing at a pixel of any map reads out the value of
// every map at that pixel.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/status.h"

namespace embedded_stereo {
namespace tools {

// One map shown in the report.
struct ReportMap {
  std::string label;       // e.g. "sad7_plain disparity"
  std::string image_file;  // PNG, relative to the report
  cv::Mat values;          // CV_32FC1 values read out under the cursor (NaN = none)
  std::string unit;        // "px", "" ...
};

struct ReportScene {
  std::string name;
  std::vector<ReportMap> maps;
  std::string summary_html;  // table of the main metrics, already HTML
};

// Writes `directory`/report.html and `directory`/data/<scene>.js (the per-pixel values, int16
// base64, value = stored / 100). `plots`: PNG files (relative) shown at the end.
Status writeHtmlReport(const std::string& directory, const std::vector<ReportScene>& scenes,
                       const std::vector<std::string>& plots, const std::string& notes_html);

}  // namespace tools
}  // namespace embedded_stereo
