// Calibration YAML <-> sensor_msgs::CameraInfo.
#include "embedded_stereo/tools/camera_info_yaml.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "embedded_stereo/tools/text_file.h"
#include "cli/yaml_document.h"

namespace embedded_stereo {
namespace tools {
namespace {

// Reads a {rows, cols, data} matrix and checks its size.
Status readMatrix(const YAML::Node& root, const std::string& key, int rows, int cols,
                  std::vector<double>* values, int* actual_cols = nullptr) {
  const YAML::Node m = root[key];
  if (!m) return Status::Error("missing '" + key + "'");
  try {
    const int r = m["rows"].as<int>();
    const int c = m["cols"].as<int>();
    const YAML::Node data = m["data"];
    if (!data.IsSequence()) return Status::Error("'" + key + "' data must be a list of numbers");
    values->clear();
    for (size_t i = 0; i < data.size(); ++i) {
      double v;
      if (!data[i].IsScalar() || !YAML::convert<double>::decode(data[i], v)) {
        return Status::Error("'" + key + "' data[" + std::to_string(i) + "] = '" +
                             (data[i].IsScalar() ? data[i].Scalar() : std::string("?")) +
                             "' is not a number (YAML spells non-finite values .nan, .inf)");
      }
      values->push_back(v);
    }
    if (r != rows || (cols >= 0 && c != cols)) {
      return Status::Error("'" + key + "' must be " + std::to_string(rows) + "x" +
                           (cols >= 0 ? std::to_string(cols) : "N") + ", is " +
                           std::to_string(r) + "x" + std::to_string(c));
    }
    if (static_cast<int>(values->size()) != r * c) {
      return Status::Error("'" + key + "' has " + std::to_string(values->size()) +
                           " values for " + std::to_string(r) + "x" + std::to_string(c));
    }
    if (actual_cols) *actual_cols = c;
  } catch (const YAML::Exception&) {
    return Status::Error("'" + key + "' must have integer rows, cols and a list of numbers as data");
  }
  return Status::Ok();
}

// A number as YAML reads it back (non-finite values as .nan, .inf, -.inf).
std::string yamlNumber(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void writeMatrix(std::ostream& out, const std::string& key, int rows, int cols,
                 const double* data) {
  out << key << ":\n  rows: " << rows << "\n  cols: " << cols << "\n  data: [";
  for (int i = 0; i < rows * cols; ++i) out << (i ? ", " : "") << yamlNumber(data[i]);
  out << "]\n";
}

}  // namespace

Status parseCameraInfoYaml(const std::string& yaml_text, const std::string& source,
                           sensor_msgs::CameraInfo* info, std::string* camera_name) {
  YAML::Node root;
  const Status loaded = loadSingleYamlDocument(yaml_text, source, &root);
  if (!loaded.ok()) return loaded;
  if (!root.IsMap()) return Status::Error(source + ": not a calibration file (expected a map)");
  sensor_msgs::CameraInfo parsed = *info;
  try {
    if (!root["image_width"] || !root["image_height"]) {
      return Status::Error(source + ": missing image_width / image_height");
    }
    const int width = root["image_width"].as<int>();
    const int height = root["image_height"].as<int>();
    if (width <= 0 || height <= 0) return Status::Error(source + ": image size must be positive");
    parsed.width = width;
    parsed.height = height;
    if (camera_name) *camera_name = root["camera_name"] ? root["camera_name"].as<std::string>() : "";
    parsed.distortion_model =
        root["distortion_model"] ? root["distortion_model"].as<std::string>() : "plumb_bob";
  } catch (const YAML::Exception&) {
    return Status::Error(source + ": image_width, image_height must be integers");
  }
  std::vector<double> k, d, r, p;
  int d_cols = 0;
  for (const Status& s : {readMatrix(root, "camera_matrix", 3, 3, &k),
                          readMatrix(root, "rectification_matrix", 3, 3, &r),
                          readMatrix(root, "projection_matrix", 3, 4, &p)}) {
    if (!s.ok()) return Status::Error(source + ": " + s.message());
  }
  if (root["distortion_coefficients"]) {
    const Status s = readMatrix(root, "distortion_coefficients", 1, -1, &d, &d_cols);
    if (!s.ok()) return Status::Error(source + ": " + s.message());
  }
  std::copy(k.begin(), k.end(), parsed.K.begin());
  std::copy(r.begin(), r.end(), parsed.R.begin());
  std::copy(p.begin(), p.end(), parsed.P.begin());
  parsed.D = d;
  *info = parsed;
  return Status::Ok();
}

Status loadCameraInfoYaml(const std::string& path, sensor_msgs::CameraInfo* info,
                          std::string* camera_name) {
  std::string text;
  const Status s = readTextFile(path, "calibration file", &text);
  if (!s.ok()) return s;
  return parseCameraInfoYaml(text, path, info, camera_name);
}

std::string toCameraInfoYaml(const sensor_msgs::CameraInfo& info, const std::string& camera_name) {
  std::ostringstream out;
  out.precision(17);
  out << "image_width: " << info.width << "\nimage_height: " << info.height
      << "\ncamera_name: " << (camera_name.empty() ? "camera" : camera_name) << "\n";
  writeMatrix(out, "camera_matrix", 3, 3, info.K.data());
  out << "distortion_model: " << (info.distortion_model.empty() ? "plumb_bob" : info.distortion_model)
      << "\n";
  writeMatrix(out, "distortion_coefficients", 1, static_cast<int>(info.D.size()), info.D.data());
  writeMatrix(out, "rectification_matrix", 3, 3, info.R.data());
  writeMatrix(out, "projection_matrix", 3, 4, info.P.data());
  return out.str();
}

Status saveCameraInfoYaml(const std::string& path, const sensor_msgs::CameraInfo& info,
                          const std::string& camera_name) {
  std::ofstream out(path);
  if (!out) return Status::Error("cannot write calibration file '" + path + "'");
  out << toCameraInfoYaml(info, camera_name);
  return out ? Status::Ok() : Status::Error("write to '" + path + "' failed");
}

sensor_msgs::CameraInfo makeRectifiedCameraInfo(int width, int height, double f, double cx,
                                                double cy, double baseline) {
  sensor_msgs::CameraInfo info;
  info.width = width;
  info.height = height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {f, 0, cx, 0, f, cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {f, 0, cx, -f * baseline, 0, f, cy, 0, 0, 0, 1, 0};
  return info;
}

}  // namespace tools
}  // namespace embedded_stereo
