#include "evaluation/evaluation_html.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>

namespace embedded_stereo {
namespace tools {
namespace {

// Values are stored as int16 hundredths (-32768 = no value): +-327 covers disparities,
// errors and confidences at 0.01 resolution.
constexpr int16_t kNoValue = -32768;
constexpr double kValueScale = 100.0;

std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = (bytes[i] << 16) | ((i + 1 < bytes.size() ? bytes[i + 1] : 0) << 8) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[n & 63] : '=';
  }
  return out;
}

std::string encodeValues(const cv::Mat& values) {
  std::vector<uint8_t> bytes;
  bytes.reserve(values.total() * 2);
  for (int y = 0; y < values.rows; ++y) {
    const float* v = values.ptr<float>(y);
    for (int x = 0; x < values.cols; ++x) {
      int16_t q = kNoValue;
      if (std::isfinite(v[x])) {
        q = static_cast<int16_t>(std::max(-32767.0, std::min(32767.0, std::round(v[x] * kValueScale))));
      }
      bytes.push_back(static_cast<uint8_t>(q & 0xff));  // little endian
      bytes.push_back(static_cast<uint8_t>((q >> 8) & 0xff));
    }
  }
  return base64(bytes);
}

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

const char* kScript = R"JS(
function decode(b64) {
  const bin = atob(b64); const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Int16Array(bytes.buffer);
}
function setupScene(id) {
  const data = EVAL_DATA[id]; if (!data) return;
  const values = data.maps.map(m => decode(m.values));
  const section = document.getElementById('scene-' + id);
  const readout = section.querySelector('.readout');
  const marks = section.querySelectorAll('.mark');
  section.querySelectorAll('.map img').forEach(img => {
    img.addEventListener('mousemove', ev => {
      const r = img.getBoundingClientRect();
      const x = Math.floor((ev.clientX - r.left) * data.width / r.width);
      const y = Math.floor((ev.clientY - r.top) * data.height / r.height);
      if (x < 0 || y < 0 || x >= data.width || y >= data.height) return;
      marks.forEach(m => {
        m.style.display = 'block';
        m.style.left = (100 * (x + 0.5) / data.width) + '%';
        m.style.top = (100 * (y + 0.5) / data.height) + '%';
      });
      let html = '<b>x ' + x + ', y ' + y + '</b>';
      data.maps.forEach((m, i) => {
        const q = values[i][y * data.width + x];
        const v = q === -32768 ? '&ndash;' : (q / 100).toFixed(2) + (m.unit ? ' ' + m.unit : '');
        html += '<span><i>' + m.label + '</i> ' + v + '</span>';
      });
      readout.innerHTML = html;
    });
  });
}
window.addEventListener('load', () => Object.keys(EVAL_DATA).forEach(setupScene));
)JS";

const char* kStyle = R"CSS(
body { font-family: sans-serif; margin: 1em; background: #fafafa; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 90%; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th { background: #eee; } td:first-child { text-align: left; }
.maps { display: flex; flex-wrap: wrap; gap: 8px; }
.map { position: relative; display: inline-block; }
.map img { display: block; width: 320px; image-rendering: pixelated; cursor: crosshair; }
.map .label { font-size: 80%; }
.frame { position: relative; }
.mark { position: absolute; display: none; width: 9px; height: 9px; margin: -5px 0 0 -5px;
        border: 1px solid #0f0; pointer-events: none; box-shadow: 0 0 0 1px #000; }
.readout { position: sticky; top: 0; background: #fff; border: 1px solid #999; padding: 4px;
           font-size: 85%; z-index: 2; min-height: 1.5em; }
.readout span { margin-left: 1em; white-space: nowrap; }
)CSS";

}  // namespace

Status writeHtmlReport(const std::string& directory, const std::vector<ReportScene>& scenes,
                       const std::vector<std::string>& plots, const std::string& notes_html) {
  ::mkdir((directory + "/data").c_str(), 0755);
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>embedded_stereo "
          "evaluation</title><style>"
       << kStyle << "</style>\n<script>var EVAL_DATA = {};</script>\n";
  for (const ReportScene& s : scenes) html << "<script src=\"data/" << s.name << ".js\"></script>\n";
  html << "<script>" << kScript << "</script></head><body>\n<h1>embedded_stereo evaluation</h1>\n"
       << notes_html << "\n<p>Move the mouse over any map: the box marks the same pixel in every "
          "map and the bar shows every map's value there.</p>\n";
  for (const ReportScene& s : scenes) {
    if (s.maps.empty()) continue;
    const cv::Size size = s.maps[0].values.size();
    std::ofstream js(directory + "/data/" + s.name + ".js");
    js << "EVAL_DATA[\"" << s.name << "\"] = {width: " << size.width << ", height: " << size.height
       << ", maps: [\n";
    for (size_t i = 0; i < s.maps.size(); ++i) {
      js << "{label: \"" << escape(s.maps[i].label) << "\", unit: \"" << s.maps[i].unit
         << "\", values: \"" << encodeValues(s.maps[i].values) << "\"}"
         << (i + 1 < s.maps.size() ? ",\n" : "\n");
    }
    js << "]};\n";
    if (!js) return Status::Error("cannot write " + directory + "/data/" + s.name + ".js");
    html << "<section id=\"scene-" << s.name << "\"><h2>" << escape(s.name) << "</h2>\n"
         << s.summary_html << "\n<div class=\"readout\">point at a map</div>\n<div class=\"maps\">\n";
    for (const ReportMap& m : s.maps) {
      html << "<div class=\"map\"><div class=\"label\">" << escape(m.label)
           << "</div><div class=\"frame\"><img src=\"" << m.image_file << "\" alt=\""
           << escape(m.label) << "\"><div class=\"mark\"></div></div></div>\n";
    }
    html << "</div></section>\n";
  }
  if (!plots.empty()) {
    html << "<h2>Plots</h2>\n";
    for (const std::string& p : plots) html << "<p><img src=\"" << p << "\" style=\"max-width:900px\"></p>\n";
  }
  html << "</body></html>\n";
  std::ofstream out(directory + "/report.html");
  out << html.str();
  if (!out) return Status::Error("cannot write " + directory + "/report.html");
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
