// stereo_match end to end through runStereoMatch(): a textured pair with a known shift,
// outputs in both formats, override order and the exit codes of bad arguments.
#include "embedded_stereo/tools/stereo_match.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "../support/test_data.h"
#include "embedded_stereo/core/rectification/affine_rectifier.h"
#include "embedded_stereo/tools/disparity_file.h"
#include "tool_test_support.h"

namespace embedded_stereo {
namespace tools {
namespace {

using tool_testing::runTool;
using tool_testing::TemporaryFolder;
using tool_testing::ToolRun;

constexpr int kShift = 8;  // true disparity of the synthetic pair, pixels

ToolRun stereoMatch(const std::vector<std::string>& arguments) {
  return runTool(&runStereoMatch, "stereo_match", arguments);
}

class StereoMatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Right view = left view moved kShift pixels to the left: d = x_l - x_r = kShift.
    const cv::Mat left = testing_support::randomImage(90, 141, CV_8UC1, 7);
    cv::Mat right = testing_support::randomImage(90, 141, CV_8UC1, 8);
    left.colRange(kShift, left.cols).copyTo(right.colRange(0, left.cols - kShift));
    left_ = folder_.file("left.png");
    right_ = folder_.file("right.png");
    ASSERT_TRUE(cv::imwrite(left_, left));
    ASSERT_TRUE(cv::imwrite(right_, right));
  }

  // Fraction of valid pixels equal to kShift (within `tolerance`) and of valid pixels, over
  // the columns whose true match lies inside the right image with its window (x >= 20).
  static void score(const cv::Mat& d, double tolerance, double* correct, double* valid) {
    int n_valid = 0, n_correct = 0, n = 0;
    for (int y = 0; y < d.rows; ++y) {
      for (int x = kShift + 12; x < d.cols; ++x, ++n) {
        const float v = d.at<float>(y, x);
        if (!std::isfinite(v)) continue;
        ++n_valid;
        if (std::abs(v - kShift) <= tolerance) ++n_correct;
      }
    }
    *correct = n_valid ? static_cast<double>(n_correct) / n_valid : 0.0;
    *valid = static_cast<double>(n_valid) / n;
  }

  TemporaryFolder folder_{"stereo_match_test"};
  std::string left_, right_;
};

TEST_F(StereoMatchTest, RawMatchingFindsTheShiftAndWritesPfm) {
  const std::string output = folder_.file("raw.pfm");
  const ToolRun run = stereoMatch({"--left", left_, "--right", right_, "--output", output, "--raw",
                                   "--window-size", "7", "--disparity-range", "24"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("valid_fraction:"), std::string::npos) << run.out;
  cv::Mat d;
  ASSERT_TRUE(readDisparityFile(output, &d).ok());
  ASSERT_EQ(d.size(), cv::Size(141, 90));
  double correct, valid;
  score(d, 0.0, &correct, &valid);
  EXPECT_GT(correct, 0.99);  // integer WTA on noise: exact
  EXPECT_GT(valid, 0.85);    // all but the top and bottom rows the window leaves out
  // The window leaves the image on the first row: invalid.
  EXPECT_FALSE(std::isfinite(d.at<float>(0, 0)));
}

TEST_F(StereoMatchTest, DefaultFilteredMatchingWritesPngDisparityTimes256) {
  const std::string output = folder_.file("filtered.png");
  const ToolRun run = stereoMatch({"--left", left_, "--right", right_, "--output", output,
                                   "--disparity-range", "32"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  const cv::Mat png = cv::imread(output, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16UC1);
  EXPECT_EQ(png.at<uint16_t>(45, 70), kShift * 256);
  EXPECT_EQ(png.at<uint16_t>(0, 0), 0);  // invalid
  cv::Mat d;
  ASSERT_TRUE(readDisparityFile(output, &d).ok());
  double correct, valid;
  score(d, 0.5, &correct, &valid);
  EXPECT_GT(correct, 0.99);
  EXPECT_GT(valid, 0.8);
}

// The outdoor presets (census, 8 semi-global paths) through the tool, and the same matcher from
// flags alone; --raw afterwards is plain SAD again.
TEST_F(StereoMatchTest, OutdoorPresetsAndCensusFlagsMatchSemiGlobally) {
  const std::string dense = folder_.file("outdoor_dense.pfm");
  ToolRun run = stereoMatch({"--left", left_, "--right", right_, "--config",
                             testing_support::sourceDir() + "/config/outdoor_dense.yaml",
                             "--disparity-range", "32", "--output", dense});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  cv::Mat d;
  ASSERT_TRUE(readDisparityFile(dense, &d).ok());
  double correct, valid;
  score(d, 0.5, &correct, &valid);
  EXPECT_GT(correct, 0.99);
  EXPECT_GT(valid, 0.999) << "the dense preset fills";

  const std::string flags = folder_.file("flags.pfm");
  const std::vector<std::string> census{"--left", left_, "--right", right_, "--cost", "census",
                                        "--aggregation", "sgm4", "--window-size", "1",
                                        "--census-width", "7", "--census-height", "5", "--sgm-p1", "6",
                                        "--sgm-p2", "90", "--sgm-p2-gradient", "16",
                                        "--disparity-range", "32", "--output", flags};
  std::vector<std::string> print = census;
  print.push_back("--print-config");
  run = stereoMatch(print);
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("aggregation: sgm4"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("census_width: 7"), std::string::npos) << run.out;
  run = stereoMatch(census);
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  ASSERT_TRUE(readDisparityFile(flags, &d).ok());
  score(d, 0.5, &correct, &valid);
  EXPECT_GT(correct, 0.99);
  EXPECT_GT(valid, 0.7);

  run = stereoMatch({"--left", left_, "--right", right_, "--cost", "census", "--window-size", "1",
                     "--raw", "--print-config", "--output", flags});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("cost: sad"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("window_size: 3"), std::string::npos) << run.out;

  run = stereoMatch({"--left", left_, "--right", right_, "--cost", "sad", "--window-size", "1"});
  EXPECT_EQ(run.exit_code, kExitBadUsage) << run.out;
  EXPECT_NE(run.err.find("window_size 1 needs a census cost"), std::string::npos) << run.err;
}

TEST_F(StereoMatchTest, RepeatPrintsTheMedianTime) {
  const ToolRun run = stereoMatch({"--left", left_, "--right", right_, "--repeat", "3",
                                   "--disparity-range", "16", "--threads", "1"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  const auto at = run.out.find("median_ms: ");
  ASSERT_NE(at, std::string::npos) << run.out;
  EXPECT_GT(std::stod(run.out.substr(at + 11)), 0.0);
}

TEST_F(StereoMatchTest, FlagsAfterConfigOverrideItAndFlagsBeforeAreOverridden) {
  const std::string config = folder_.file("c.yaml");
  std::ofstream(config) << "window_size: 5\ndisparity_range: 40\nprefilter: log\n";
  ToolRun run = stereoMatch({"--window-size", "13", "--prefilter", "xsobel", "--config", config,
                             "--window-size", "7", "--print-config"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("window_size: 7\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("disparity_range: 40\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("prefilter: log\n"), std::string::npos) << run.out;
  // --raw where it stands; a later flag turns subpixel back on.
  run = stereoMatch({"--raw", "--subpixel=parabola", "--print-config"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("subpixel: parabola\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("left_right_check: false\n"), std::string::npos) << run.out;
  // The cost, aggregation, census and semi-global options are flags too.
  run = stereoMatch({"--cost", "census_sad", "--aggregation=sgm8", "--window-size", "1",
                     "--census-width", "7", "--census-height", "9", "--sgm-p1", "4",
                     "--sgm-p2", "80", "--sgm-p2-gradient", "12", "--print-config"});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  for (const char* line : {"cost: census_sad\n", "aggregation: sgm8\n", "window_size: 1\n",
                           "census_width: 7\n", "census_height: 9\n", "sgm_p1: 4\n",
                           "sgm_p2: 80\n", "sgm_p2_gradient: 12\n"}) {
    EXPECT_NE(run.out.find(line), std::string::npos) << line << run.out;
  }
  run = stereoMatch({"--cost", "ncc", "--print-config"});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  EXPECT_NE(run.err.find("cost"), std::string::npos) << run.err;
}

TEST_F(StereoMatchTest, ShippedDefaultConfigGivesTheSameResultAsNoConfig) {
  const std::string a = folder_.file("a.pfm"), b = folder_.file("b.pfm");
  const std::string config = testing_support::sourceDir() + "/config/default.yaml";
  ASSERT_EQ(stereoMatch({"--left", left_, "--right", right_, "--output", a}).exit_code, kExitOk);
  const ToolRun run = stereoMatch({"--config", config, "--left", left_, "--right", right_,
                                   "--output", b});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  cv::Mat da, db;
  ASSERT_TRUE(readDisparityFile(a, &da).ok());
  ASSERT_TRUE(readDisparityFile(b, &db).ok());
  ASSERT_EQ(da.size(), db.size());
  int different = 0;
  for (int y = 0; y < da.rows; ++y) {
    for (int x = 0; x < da.cols; ++x) {
      const float a = da.at<float>(y, x), b = db.at<float>(y, x);
      if (!(a == b || (std::isnan(a) && std::isnan(b)))) ++different;
    }
  }
  EXPECT_EQ(different, 0);
}

TEST_F(StereoMatchTest, BadArgumentsPrintUsageAndExit2) {
  const std::string bad_config = folder_.file("bad.yaml");
  std::ofstream(bad_config) << "window_size: 9\nwindow: 3\n";
  const std::vector<std::vector<std::string>> cases = {
      {},
      {"--left", left_},
      {"--left", left_, "--right", right_, "--no-such-flag", "1"},
      {"--left", left_, "--right", right_, "--window-size"},
      {"--left", left_, "--right", right_, "--window-size", "8"},
      {"--left", left_, "--right", right_, "--window-size", "nine"},
      {"--left", left_, "--right", right_, "--left-right-check", "maybe"},
      {"--left", left_, "--right", right_, "--disparity-range", "0"},
      {"--left", left_, "--right", right_, "--output", folder_.file("out.jpg")},
      {"--left", left_, "--right", right_, "--repeat", "0"},
      {"--left", left_, "--right", right_, "--config", bad_config},
      {"--left", left_, "--right", right_, "--config", folder_.file("missing.yaml")},
      {"--left", left_, "--right", right_, "stray"},
  };
  for (const auto& arguments : cases) {
    std::string joined;
    for (const auto& a : arguments) joined += a + " ";
    const ToolRun run = stereoMatch(arguments);
    EXPECT_EQ(run.exit_code, kExitBadUsage) << joined;
    EXPECT_NE(run.err.find("usage: stereo_match"), std::string::npos) << joined << "\n" << run.err;
  }
}

TEST_F(StereoMatchTest, UnreadableOrMismatchedInputFailsWithExit1) {
  const std::string small = folder_.file("small.png");
  ASSERT_TRUE(cv::imwrite(small, testing_support::randomImage(40, 50, CV_8UC1, 3)));
  for (const auto& arguments : std::vector<std::vector<std::string>>{
           {"--left", folder_.file("missing.png"), "--right", right_},
           {"--left", left_, "--right", small},
           {"--left", left_, "--right", right_, "--output", folder_.file("no/such/dir/d.pfm")}}) {
    const ToolRun run = stereoMatch(arguments);
    EXPECT_EQ(run.exit_code, kExitFailure) << arguments[1] << " " << arguments[3];
    EXPECT_NE(run.err.find("stereo_match: "), std::string::npos);
  }
}

TEST_F(StereoMatchTest, HelpGoesToStdoutAndListsEveryOption) {
  const ToolRun run = stereoMatch({"--help"});
  EXPECT_EQ(run.exit_code, kExitOk);
  for (const char* flag : {"--window-size", "--min-disparity", "--disparity-range", "--prefilter",
                           "--subpixel", "--left-right-check", "--uniqueness-ratio",
                           "--cost-threshold-check", "--threads", "--raw", "--repeat", "--config",
                           "--cost", "--aggregation", "--census-width", "--census-height",
                           "--sgm-p1", "--sgm-p2", "--sgm-p2-gradient"}) {
    EXPECT_NE(run.out.find(flag), std::string::npos) << flag;
  }
}

// Issue 7: a directory given as --config was silently ignored, a multi-document YAML silently
// used its first document, and an unwritable --output was found only after the matching.
TEST_F(StereoMatchTest, DirectoryOrMultiDocumentConfigsAndUnwritableOutputsAreRefused) {
  const std::string two_documents = folder_.file("two.yaml");
  std::ofstream(two_documents) << "window_size: 7\n---\nwindow_size: 11\n";
  ToolRun run = stereoMatch({"--left", left_, "--right", right_, "--config", folder_.file("")});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  EXPECT_NE(run.err.find("is a directory, not a file"), std::string::npos) << run.err;
  run = stereoMatch({"--left", left_, "--right", right_, "--config", two_documents});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  EXPECT_NE(run.err.find("holds 2 YAML documents"), std::string::npos) << run.err;
  run = stereoMatch({"--config", folder_.file("missing.yaml"), "--print-config"});
  EXPECT_EQ(run.exit_code, kExitBadUsage);
  EXPECT_NE(run.err.find("cannot read config file"), std::string::npos) << run.err;

  // The output check comes before the matching: --repeat would print a timing otherwise.
  run = stereoMatch({"--left", left_, "--right", right_, "--repeat", "3", "--output",
                     folder_.file("no/such/dir/d.pfm")});
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("cannot write output"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("median_ms"), std::string::npos) << "matched before refusing";
  const std::string directory_output = folder_.file("out.pfm");
  std::filesystem::create_directories(directory_output);
  run = stereoMatch({"--left", left_, "--right", right_, "--repeat", "2", "--output", directory_output});
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("is a directory, not a file"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("median_ms"), std::string::npos);
  // A writable output that did not exist is not left behind by the check when the run fails.
  const std::string fresh = folder_.file("fresh.pfm");
  run = stereoMatch({"--left", folder_.file("missing.png"), "--right", right_, "--output", fresh});
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_FALSE(std::filesystem::exists(fresh));
}

// Issue 8: the FPGA backend from the command line, on the in-process device model, writes
// what the CPU backend writes, byte for byte.
TEST_F(StereoMatchTest, TheFpgaBackendOnTheDeviceModelWritesTheCpusOutput) {
  const std::string cpu_out = folder_.file("cpu.pfm"), fpga_out = folder_.file("fpga.pfm");
  ToolRun run = stereoMatch({"--left", left_, "--right", right_, "--disparity-range", "32", "--output", cpu_out});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  run = stereoMatch({"--left", left_, "--right", right_, "--disparity-range", "32", "--backend",
                     "embedded_stereo/fpga", "--device", "model", "--output", fpga_out});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  // The defaults' checks are what the device runs: the compact mode, one word a pixel.
  EXPECT_NE(run.out.find("backend: fpga (compact)\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("checks: on the device (compact mode"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("modelled hardware frame rate (Hz): "), std::string::npos) << run.out;
  auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string cpu_bytes = bytes(cpu_out);
  EXPECT_FALSE(cpu_bytes.empty());
  EXPECT_TRUE(cpu_bytes == bytes(fpga_out)) << "the FPGA backend's disparity differs from the CPU's";
  // The RTL core under Verilator, the same.
  run = stereoMatch({"--left", left_, "--right", right_, "--disparity-range", "32", "--backend",
                     "embedded_stereo/fpga", "--device", "verilator", "--device-timeout", "30", "--output", fpga_out});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("backend: fpga (compact)\n"), std::string::npos) << run.out;
  EXPECT_TRUE(cpu_bytes == bytes(fpga_out)) << "the RTL core's disparity differs from the CPU's";
  // A check the device does not run: the evidence mode and the host's filter, the same output.
  const std::string cpu_textured = folder_.file("cpu_textured.pfm");
  run = stereoMatch({"--left", left_, "--right", right_, "--disparity-range", "32", "--texture-check", "true",
                     "--output", cpu_textured});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  run = stereoMatch({"--left", left_, "--right", right_, "--disparity-range", "32", "--texture-check", "true",
                     "--backend", "embedded_stereo/fpga", "--device", "model", "--output", fpga_out});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("backend: fpga\n"), std::string::npos) << run.out;
  EXPECT_TRUE(bytes(cpu_textured) == bytes(fpga_out)) << "the evidence mode's disparity differs from the CPU's";
  // A device that fails every frame: the fallback answers, the output is the same.
  run = stereoMatch({"--left", left_, "--right", right_, "--disparity-range", "32", "--backend",
                     "embedded_stereo/fpga", "--device", "model:checksum:1", "--output", fpga_out});
  ASSERT_EQ(run.exit_code, kExitOk) << run.err;
  EXPECT_NE(run.out.find("backend: cpu (fallback: checksum mismatch"), std::string::npos) << run.out;
  // ... and without a fallback the run fails.
  run = stereoMatch({"--left", left_, "--right", right_, "--disparity-range", "32", "--backend",
                     "embedded_stereo/fpga", "--device", "model:checksum:1", "--fallback", "none"});
  EXPECT_EQ(run.exit_code, kExitFailure);
  EXPECT_NE(run.err.find("frame dropped (fallback none)"), std::string::npos) << run.err;
  for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
           {"--left", left_, "--right", right_, "--device", "model"},                      // cpu + device
           {"--left", left_, "--right", right_, "--backend", "embedded_stereo/gpu"},
           {"--left", left_, "--right", right_, "--backend", "embedded_stereo/fpga", "--window-size", "13"},
           {"--left", left_, "--right", right_, "--backend", "embedded_stereo/fpga", "--device", "usb:1"}}) {
    run = stereoMatch(bad);
    EXPECT_EQ(run.exit_code, kExitBadUsage) << bad.back() << ": " << run.err;
  }
}

// --affine FILE.yaml: the right image goes through AffineRectifier before matching, so the
// output equals matching the pair whose right image was corrected by hand, bit for bit.
TEST_F(StereoMatchTest, AffineCorrectsTheRightImageAsAffineRectifierDoesByHand) {
  AffineCorrection correction;
  correction.roll_degrees = 1.0;
  correction.ty = 1.5;
  correction.tx = -2.0;
  const std::string yaml = folder_.file("affine.yaml");
  ASSERT_TRUE(writeAffineCorrection(yaml, correction).ok());
  const cv::Mat right = cv::imread(right_, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(right.type(), CV_8UC1);
  AffineRectifier rectifier;
  ASSERT_TRUE(rectifier.configure(correction, right.size()).ok());
  cv::Mat corrected;
  ASSERT_TRUE(rectifier.apply(right, &corrected).ok());
  const std::string corrected_right = folder_.file("right_corrected.png");
  ASSERT_TRUE(cv::imwrite(corrected_right, corrected));

  const std::vector<std::string> common = {"--left", left_, "--disparity-range", "24"};
  const auto run = [&](const std::vector<std::string>& extra, const std::string& output) {
    std::vector<std::string> arguments = common;
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    arguments.insert(arguments.end(), {"--output", output});
    const ToolRun r = stereoMatch(arguments);
    EXPECT_EQ(r.exit_code, kExitOk) << r.err;
    cv::Mat d;
    EXPECT_TRUE(readDisparityFile(output, &d).ok());
    return d;
  };
  const cv::Mat with_flag = run({"--right", right_, "--affine", yaml}, folder_.file("flag.pfm"));
  const cv::Mat by_hand = run({"--right", corrected_right}, folder_.file("hand.pfm"));
  const cv::Mat without = run({"--right", right_}, folder_.file("none.pfm"));
  ASSERT_EQ(with_flag.size(), by_hand.size());
  ASSERT_EQ(with_flag.type(), CV_32FC1);
  int different_from_hand = 0, different_from_none = 0;
  for (int y = 0; y < with_flag.rows; ++y) {
    for (int x = 0; x < with_flag.cols; ++x) {
      const float a = with_flag.at<float>(y, x), b = by_hand.at<float>(y, x), c = without.at<float>(y, x);
      different_from_hand += std::memcmp(&a, &b, sizeof(float)) != 0;
      different_from_none += std::memcmp(&a, &c, sizeof(float)) != 0;
    }
  }
  EXPECT_EQ(different_from_hand, 0);
  EXPECT_GT(different_from_none, with_flag.total() / 4) << "the correction must change the result";
  // The shipped identity file changes nothing.
  const cv::Mat identity = run({"--right", right_, "--affine", testing_support::sourceDir() + "/config/affine_identity.yaml"},
                               folder_.file("identity.pfm"));
  int different_from_identity = 0;
  for (int y = 0; y < identity.rows; ++y) {
    different_from_identity += std::memcmp(identity.ptr(y), without.ptr(y), identity.cols * sizeof(float)) != 0;
  }
  EXPECT_EQ(different_from_identity, 0);
}

TEST_F(StereoMatchTest, BadAffineFilesAreRefusedWithExit2) {
  const std::string unknown_key = folder_.file("unknown.yaml");
  std::ofstream(unknown_key) << "roll: 1\n";
  const std::string too_far = folder_.file("too_far.yaml");
  std::ofstream(too_far) << "tx: 40\n";  // beyond a quarter of the 141-pixel width
  const struct {
    std::string file, expected;
  } cases[] = {{folder_.file("missing.yaml"), "missing.yaml"}, {unknown_key, "'roll'"}, {too_far, "tx"}};
  for (const auto& k : cases) {
    const ToolRun run = stereoMatch({"--left", left_, "--right", right_, "--affine", k.file});
    EXPECT_EQ(run.exit_code, kExitBadUsage) << k.file;
    EXPECT_NE(run.err.find("--affine"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(k.expected), std::string::npos) << run.err;
  }
  const ToolRun help = stereoMatch({"--help"});
  EXPECT_NE(help.out.find("--affine FILE.yaml"), std::string::npos);
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
