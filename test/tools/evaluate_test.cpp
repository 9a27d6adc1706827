// The evaluate tool end to end: bad arguments, a synthetic scene with a known answer, and
// Tsukuba against the thesis's numbers (skipped when ../shared/data is absent).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <rosbag/bag.h>
#include <sensor_msgs/image_encodings.h>
#include <stereo_msgs/DisparityImage.h>

#include "../support/test_data.h"
#include "embedded_stereo/tools/disparity_file.h"
#include "embedded_stereo/tools/evaluate.h"
#include "embedded_stereo/tools/stereo_match.h"

namespace embedded_stereo {
namespace {

std::string makeTempDir() {
  char pattern[] = "/tmp/evaluate_testXXXXXX";
  const char* dir = mkdtemp(pattern);
  return dir == nullptr ? std::string() : std::string(dir);
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// Removes a folder this test made under /tmp.
void removeTree(const std::string& dir) {
  if (dir.rfind("/tmp/evaluate_test", 0) == 0) std::system(("rm -rf '" + dir + "'").c_str());
}

int run(const std::vector<std::string>& args, std::string* err_text = nullptr) {
  std::vector<const char*> argv{"evaluate"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int rc = tools::runEvaluate(static_cast<int>(argv.size()), argv.data(), out, err);
  if (err_text != nullptr) *err_text = err.str();
  return rc;
}

// The CSV line whose first three fields are scene, configuration, region; split on commas.
std::vector<std::string> csvRow(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key + ",", 0) != 0) continue;
    std::vector<std::string> fields;
    std::stringstream s(line);
    std::string f;
    while (std::getline(s, f, ',')) fields.push_back(f);
    return fields;
  }
  return {};
}

// Column index of `name` in the header of `file`.
int column(const std::string& file, const std::string& name) {
  std::ifstream in(file);
  std::string header, f;
  std::getline(in, header);
  std::stringstream s(header);
  for (int i = 0; std::getline(s, f, ','); ++i) {
    if (f == name) return i;
  }
  return -1;
}

// left.png, right.png and gt.png (scale 8) in `dir`: a fronto-parallel random-texture plane at
// `disparity`, its ground truth known inside `known` only.
bool writePlaneScene(const std::string& dir, cv::Size size, int disparity, cv::Rect known, unsigned seed) {
  const cv::Mat right = testing_support::randomImage(size.height, size.width, CV_8UC1, seed);
  cv::Mat left(size, CV_8UC1, cv::Scalar(0));
  for (int x = disparity; x < size.width; ++x) right.col(x - disparity).copyTo(left.col(x));
  cv::Mat gt(size, CV_8UC1, cv::Scalar(0));
  gt(known).setTo(disparity * 8);
  return cv::imwrite(dir + "/left.png", left) && cv::imwrite(dir + "/right.png", right) &&
         cv::imwrite(dir + "/gt.png", gt);
}

TEST(EvaluateTool, BadArgumentsAreUsageErrors) {
  std::string err;
  EXPECT_EQ(run({}, &err), tools::kExitBadUsage);
  EXPECT_NE(err.find("--output"), std::string::npos) << err;
  EXPECT_EQ(run({"--output", "/tmp/x", "--frobnicate", "1"}, &err), tools::kExitBadUsage);
  EXPECT_NE(err.find("frobnicate"), std::string::npos) << err;
  EXPECT_EQ(run({"--output", "/tmp/x", "--left", "a.png"}, &err), tools::kExitBadUsage);
  EXPECT_EQ(run({"--output", "/tmp/x"}, &err), tools::kExitBadUsage);
  EXPECT_EQ(run({"--help"}), tools::kExitOk);
}

TEST(EvaluateTool, MissingSceneFailsWithItsName) {
  const std::string dir = makeTempDir();
  std::string err;
  EXPECT_EQ(run({"/nonexistent/scene", "--output", dir}, &err), tools::kExitFailure);
  EXPECT_NE(err.find("/nonexistent/scene"), std::string::npos) << err;
  removeTree(dir);
}

// A fronto-parallel random-texture plane at disparity 4: plain SAD finds it everywhere the
// windows fit, so the bad-pixel rates are 0 and the report has every file.
TEST(EvaluateTool, SyntheticPlaneIsMatchedExactly) {
  const std::string dir = makeTempDir();
  ASSERT_FALSE(dir.empty());
  ASSERT_TRUE(writePlaneScene(dir, cv::Size(64, 40), 4, cv::Rect(12, 4, 48, 32), 7));
  const std::string out = dir + "/out";
  std::string err;
  ASSERT_EQ(run({"--left", dir + "/left.png", "--right", dir + "/right.png", "--gt", dir + "/gt.png",
                 "--gt-scale", "8", "--output", out, "--no-plots"}, &err),
            tools::kExitOk)
      << err;
  for (const char* f : {"metrics.csv", "metrics.json", "confidence.csv", "sparsification.csv",
                        "error_profile.csv", "window_sweep.csv", "report.html", "data/left.js",
                        "images/left_sad7_plain_disparity.png", "ply/left_sad7_plain.ply"}) {
    EXPECT_TRUE(exists(out + "/" + f)) << f;
  }
  const std::string metrics = out + "/metrics.csv";
  const std::vector<std::string> row = csvRow(metrics, "left,sad7_plain,known");
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[column(metrics, "pixels")], "1536");
  EXPECT_EQ(row[column(metrics, "bad_1")], "0");
  EXPECT_EQ(row[column(metrics, "thesis_count")], "0");
  EXPECT_EQ(row[column(metrics, "density")], "1");
  EXPECT_EQ(row[column(metrics, "d1")], "0");
  EXPECT_EQ(row[column(metrics, "d1_valid")], "0");
  removeTree(dir);
}

// The outdoor presets (census, semi-global, window 1) are evaluated like any preset: their rows
// are in the tables, not "skipped" for evidence planes they cannot give (texture needs a window
// of 3, the small window the SAD block matcher). A random-texture plane at disparity 6.
TEST(EvaluateTool, OutdoorPresetsAreEvaluated) {
  const std::string dir = makeTempDir();
  ASSERT_FALSE(dir.empty());
  ASSERT_TRUE(writePlaneScene(dir, cv::Size(180, 48), 6, cv::Rect(20, 8, 150, 32), 9));
  const std::string out = dir + "/out";
  std::string err;
  ASSERT_EQ(run({"--left", dir + "/left.png", "--right", dir + "/right.png", "--gt", dir + "/gt.png",
                 "--gt-scale", "8", "--config", testing_support::sourceDir() + "/config/outdoor_dense.yaml",
                 "--config", testing_support::sourceDir() + "/config/outdoor_sparse.yaml",
                 "--no-builtins", "--no-plots", "--no-ply", "--output", out}, &err),
            tools::kExitOk)
      << err;
  const std::string metrics = out + "/metrics.csv";
  for (const char* preset : {"outdoor_dense", "outdoor_sparse"}) {
    const std::vector<std::string> row = csvRow(metrics, std::string("left,") + preset + ",known");
    ASSERT_FALSE(row.empty()) << preset << " has no row in " << metrics;
    EXPECT_EQ(row[column(metrics, "pixels")], "4800") << preset;
    EXPECT_EQ(row[column(metrics, "d1_valid")], "0") << preset;
    EXPECT_GT(std::atof(row[column(metrics, "density")].c_str()), 0.9) << preset;
  }
  removeTree(dir);
}

// A recorded DisparityImage per frame in a bag, and a .pfm file, are evaluated like a
// configuration: frame 0 is exact, frame 1 is off by 2 px everywhere.
TEST(EvaluateTool, RecordedBagFramesAndFilesAreEvaluated) {
  const std::string dir = makeTempDir();
  ASSERT_FALSE(dir.empty());
  const cv::Mat right = testing_support::randomImage(24, 40, CV_8UC1, 11);
  cv::Mat gt(24, 40, CV_8UC1, cv::Scalar(3 * 4));  // 3 px at scale 4
  ASSERT_TRUE(cv::imwrite(dir + "/left.png", right) && cv::imwrite(dir + "/right.png", right) &&
              cv::imwrite(dir + "/gt.png", gt));
  {
    rosbag::Bag bag(dir + "/recorded.bag", rosbag::bagmode::Write);
    for (int frame = 0; frame < 2; ++frame) {
      stereo_msgs::DisparityImage msg;
      msg.image.height = 24;
      msg.image.width = 40;
      msg.image.encoding = sensor_msgs::image_encodings::TYPE_32FC1;
      msg.image.step = 40 * sizeof(float);
      msg.image.data.resize(msg.image.step * 24);
      msg.min_disparity = 0.0f;
      msg.max_disparity = 31.0f;
      // Geometric disparity = pixel disparity - (cx_l - cx_r); --cx-offset 0.5 adds it back.
      const float value = (frame == 0 ? 3.0f : 5.0f) - 0.5f;
      float* data = reinterpret_cast<float*>(msg.image.data.data());
      for (int i = 0; i < 24 * 40; ++i) data[i] = value;
      bag.write("/stereo/disparity", ros::Time(1 + frame, 0), msg);
    }
  }
  cv::Mat file_map(24, 40, CV_32FC1, cv::Scalar(3.0f));
  file_map.colRange(0, 10).setTo(std::nanf(""));
  ASSERT_TRUE(tools::writeDisparityFile(dir + "/mine.pfm", file_map).ok());
  const std::string out = dir + "/out";
  std::string err;
  ASSERT_EQ(run({"--left", dir + "/left.png", "--right", dir + "/right.png", "--gt", dir + "/gt.png",
                 "--gt-scale", "4", "--bag", dir + "/recorded.bag", "--cx-offset", "0.5",
                 "--disparity", dir + "/mine.pfm", "--no-builtins", "--no-plots", "--no-ply",
                 "--no-window-sweep", "--output", out}, &err),
            tools::kExitOk)
      << err;
  const std::string metrics = out + "/metrics.csv";
  std::vector<std::string> row = csvRow(metrics, "left,bag_frame0,known");
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[column(metrics, "bad_1")], "0");
  row = csvRow(metrics, "left,bag_frame1,known");
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[column(metrics, "bad_1")], "1");
  EXPECT_EQ(row[column(metrics, "thesis_count")], "960");
  EXPECT_EQ(row[column(metrics, "thesis_sum")], "30720");  // 960 x 32 sixteenths
  row = csvRow(metrics, "left,file_mine,known");
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[column(metrics, "density")], "0.75");
  EXPECT_EQ(row[column(metrics, "bad_valid_1")], "0");
  // A bag without the topic is an error naming it.
  EXPECT_EQ(run({"--left", dir + "/left.png", "--right", dir + "/right.png", "--gt", dir + "/gt.png",
                 "--bag", dir + "/recorded.bag", "--topic", "/nothing", "--output", out}, &err),
            tools::kExitFailure);
  EXPECT_NE(err.find("/nothing"), std::string::npos) << err;
  removeTree(dir);
}

// KITTI's D1 (|d - gt| > 3 px and > 5 % of gt) next to the Middlebury rates, in metrics.csv,
// metrics.json, window_sweep.csv's header and the report: gt 20 px everywhere; a quarter of the
// map missing, a quarter at 23.5 (D1-bad: 3.5 > 3 and > 1), a quarter at 22.9 (D1-good: 2.9)
// and a quarter exact.
TEST(EvaluateTool, D1RatesAreReportedWithAndWithoutMissingPixels) {
  const std::string dir = makeTempDir();
  ASSERT_FALSE(dir.empty());
  const cv::Mat image = testing_support::randomImage(24, 40, CV_8UC1, 5);
  const cv::Mat gt(24, 40, CV_8UC1, cv::Scalar(20 * 4));  // 20 px at scale 4
  ASSERT_TRUE(cv::imwrite(dir + "/left.png", image) && cv::imwrite(dir + "/right.png", image) &&
              cv::imwrite(dir + "/gt.png", gt));
  cv::Mat map(24, 40, CV_32FC1, cv::Scalar(20.0f));
  map.colRange(0, 10).setTo(std::nanf(""));
  map.colRange(10, 20).setTo(23.5f);
  map.colRange(20, 30).setTo(22.9f);
  ASSERT_TRUE(tools::writeDisparityFile(dir + "/quarters.pfm", map).ok());
  const std::string out = dir + "/out";
  std::string err;
  ASSERT_EQ(run({"--left", dir + "/left.png", "--right", dir + "/right.png", "--gt", dir + "/gt.png",
                 "--gt-scale", "4", "--disparity", dir + "/quarters.pfm", "--no-builtins",
                 "--no-plots", "--no-ply", "--output", out}, &err),
            tools::kExitOk)
      << err;
  const std::string metrics = out + "/metrics.csv";
  ASSERT_GE(column(metrics, "d1"), 0);
  ASSERT_GE(column(metrics, "d1_valid"), 0);
  const std::vector<std::string> row = csvRow(metrics, "left,file_quarters,known");
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[column(metrics, "pixels")], "960");
  EXPECT_EQ(row[column(metrics, "valid")], "720");
  EXPECT_EQ(row[column(metrics, "d1")], "0.5");  // (240 bad + 240 missing) / 960
  EXPECT_DOUBLE_EQ(std::atof(row[column(metrics, "d1_valid")].c_str()), 0.33333333);  // 240 / 720
  EXPECT_EQ(row[column(metrics, "bad_1")], "0.75");  // 2.9 is > 1 px bad for Middlebury
  EXPECT_DOUBLE_EQ(std::atof(row[column(metrics, "bad_valid_1")].c_str()), 0.66666667);
  std::ifstream json_in(out + "/metrics.json");
  std::stringstream json;
  json << json_in.rdbuf();
  EXPECT_NE(json.str().find("\"d1\": 0.5, \"d1_valid\": 0.33333333"), std::string::npos);
  const std::string sweep = out + "/window_sweep.csv";
  EXPECT_GE(column(sweep, "d1"), 0);
  EXPECT_GE(column(sweep, "d1_valid"), 0);
  std::ifstream html_in(out + "/report.html");
  std::stringstream html;
  html << html_in.rdbuf();
  EXPECT_NE(html.str().find("<th>D1 nonocc %</th><th>D1 among valid nonocc %</th>"),
            std::string::npos);
  removeTree(dir);
}

TEST(EvaluateTool, TsukubaReproducesTheThesisPlainSad) {
  const std::string data = testing_support::sharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data absent: Tsukuba run not checked";
  const std::string out = makeTempDir();
  std::string err;
  ASSERT_EQ(run({data + "/middlebury/tsukuba", "--output", out, "--no-ply", "--plot-script",
                 testing_support::sourceDir() + "/scripts/plot_evaluation.py"}, &err),
            tools::kExitOk)
      << err;
  const std::string metrics = out + "/metrics.csv";
  std::vector<std::string> row = csvRow(metrics, "tsukuba,sad7_plain,known");
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[column(metrics, "pixels")], "87696");  // the thesis's "entire image"
  const double count = std::atof(row[column(metrics, "thesis_count")].c_str());
  EXPECT_NEAR(count, 28990, 0.02 * 28990);  // thesis Table 5-2, 7x7
  // The anchors ran in the same run, and the thesis's best method beats plain SAD.
  EXPECT_FALSE(csvRow(metrics, "tsukuba,opencv_bm,nonocc").empty());
  EXPECT_FALSE(csvRow(metrics, "tsukuba,opencv_sgbm,nonocc").empty());
  row = csvRow(metrics, "tsukuba,sad7_minwindow_nearest,known");
  ASSERT_FALSE(row.empty());
  EXPECT_NEAR(std::atof(row[column(metrics, "thesis_count")].c_str()), 21663, 0.02 * 21663);
  // Occluded region = all.png - nonocc.png: 2258 pixels (thesis Table 6-1).
  row = csvRow(metrics, "tsukuba,sad7_plain,occluded");
  ASSERT_FALSE(row.empty());
  EXPECT_EQ(row[column(metrics, "pixels")], "2258");
  EXPECT_TRUE(exists(out + "/report.html"));
  EXPECT_TRUE(exists(out + "/data/tsukuba.js"));
  EXPECT_TRUE(exists(out + "/images/tsukuba_opencv_sgbm_error.png"));

  // The thesis-tables mode writes the reproduction with the 7x7 row within 2 %.
  ASSERT_EQ(run({"--thesis-tables", data + "/middlebury/tsukuba", "--output", out}, &err),
            tools::kExitOk)
      << err;
  std::ifstream md(out + "/thesis_reproduction.md");
  std::stringstream text;
  text << md.rdbuf();
  const std::string doc = text.str();
  const auto at = doc.find("| 7x7 | ");
  ASSERT_NE(at, std::string::npos);
  const double ours = std::atof(doc.c_str() + at + 8);
  EXPECT_NEAR(ours, 28990, 0.02 * 28990);
  removeTree(out);
}

}  // namespace
}  // namespace embedded_stereo
