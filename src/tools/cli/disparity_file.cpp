// .pfm and 16-bit .png disparity files.
#include "embedded_stereo/tools/disparity_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include <opencv2/imgcodecs.hpp>

namespace embedded_stereo {
namespace tools {
namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == suffix;
}

bool hostIsLittleEndian() {
  const uint16_t probe = 1;
  uint8_t first;
  std::memcpy(&first, &probe, 1);
  return first == 1;
}

Status writePfm(const std::string& path, const cv::Mat& disparity) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return Status::Error("cannot write '" + path + "'");
  // Negative scale = little endian. Rows are stored bottom to top.
  out << "Pf\n" << disparity.cols << " " << disparity.rows << "\n"
      << (hostIsLittleEndian() ? "-1" : "1") << "\n";
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> row(disparity.cols);
  for (int y = disparity.rows - 1; y >= 0; --y) {
    const float* d = disparity.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) row[x] = std::isfinite(d[x]) ? d[x] : inf;
    out.write(reinterpret_cast<const char*>(row.data()), sizeof(float) * row.size());
  }
  return out ? Status::Ok() : Status::Error("write to '" + path + "' failed");
}

Status readPfm(const std::string& path, cv::Mat* disparity) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error("cannot read '" + path + "'");
  std::string magic;
  int cols = 0, rows = 0;
  double scale = 0;
  in >> magic >> cols >> rows >> scale;
  in.get();  // the single whitespace after the header
  if (!in || magic != "Pf" || cols <= 0 || rows <= 0 || !(scale != 0) || !std::isfinite(scale)) {
    return Status::Error("'" + path + "' is not a single-channel PFM file");
  }
  // The header's size must match the data that follows: a corrupt header must not make us
  // allocate gigabytes (or overflow) before the read finds the file short.
  const std::streamoff data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff data_bytes = in.tellg() - data_start;
  in.seekg(data_start);
  if (static_cast<uint64_t>(cols) * static_cast<uint64_t>(rows) * sizeof(float) >
      static_cast<uint64_t>(std::max<std::streamoff>(data_bytes, 0))) {
    return Status::Error("'" + path + "' is truncated: its header says " + std::to_string(cols) +
                         "x" + std::to_string(rows) + " but " + std::to_string(data_bytes) +
                         " bytes of data follow");
  }
  const bool file_little = scale < 0;
  cv::Mat d(rows, cols, CV_32FC1);
  for (int y = rows - 1; y >= 0; --y) {
    in.read(reinterpret_cast<char*>(d.ptr<float>(y)), sizeof(float) * cols);
    if (file_little != hostIsLittleEndian()) {
      auto* bytes = reinterpret_cast<uint8_t*>(d.ptr<float>(y));
      for (int x = 0; x < cols; ++x) std::reverse(bytes + 4 * x, bytes + 4 * x + 4);
    }
  }
  if (!in) return Status::Error("'" + path + "' is truncated");
  for (int y = 0; y < rows; ++y) {
    float* p = d.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      if (!std::isfinite(p[x])) p[x] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  *disparity = d;
  return Status::Ok();
}

}  // namespace

bool isDisparityFileName(const std::string& path) {
  return endsWith(path, ".pfm") || endsWith(path, ".png");
}

Status writeDisparityFile(const std::string& path, const cv::Mat& disparity, int* unrepresentable) {
  if (disparity.type() != CV_32FC1 || disparity.empty()) {
    return Status::Error("disparity to write must be a non-empty CV_32FC1 image");
  }
  if (unrepresentable) *unrepresentable = 0;
  if (endsWith(path, ".pfm")) return writePfm(path, disparity);
  if (!endsWith(path, ".png")) {
    return Status::Error("output '" + path + "' must end in .pfm or .png");
  }
  cv::Mat png(disparity.size(), CV_16UC1);
  const double max_value = std::numeric_limits<uint16_t>::max();
  int lost = 0;
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    uint16_t* p = png.ptr<uint16_t>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      const double v = std::isfinite(d[x]) ? std::round(d[x] * kPngDisparityScale) : 0.0;
      const bool fits = v >= 1.0 && v <= max_value;
      if (std::isfinite(d[x]) && !fits) ++lost;
      p[x] = fits ? static_cast<uint16_t>(v) : 0;
    }
  }
  if (unrepresentable) *unrepresentable = lost;
  try {
    if (!cv::imwrite(path, png)) return Status::Error("cannot write '" + path + "'");
  } catch (const cv::Exception& e) {
    return Status::Error("cannot write '" + path + "': " + e.what());
  }
  return Status::Ok();
}

Status readDisparityFile(const std::string& path, cv::Mat* disparity) {
  if (endsWith(path, ".pfm")) return readPfm(path, disparity);
  if (!endsWith(path, ".png")) return Status::Error("'" + path + "' must end in .pfm or .png");
  const cv::Mat png = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (png.empty() || png.type() != CV_16UC1) {
    return Status::Error("'" + path + "' is not a 16-bit single-channel PNG");
  }
  cv::Mat d(png.size(), CV_32FC1);
  for (int y = 0; y < png.rows; ++y) {
    const uint16_t* p = png.ptr<uint16_t>(y);
    float* o = d.ptr<float>(y);
    for (int x = 0; x < png.cols; ++x) {
      o[x] = p[x] == 0 ? std::numeric_limits<float>::quiet_NaN()
                       : static_cast<float>(p[x] / kPngDisparityScale);
    }
  }
  *disparity = d;
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
