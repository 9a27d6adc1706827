// Bounded, seeded fuzzing of what the tools read (issue 7): option YAML, calibration YAML,
// pair lists, disparity files (.pfm, .png) and input images, through the readers and the
// tools' own entry points (runStereoMatch, runMakeStereoBag). Every input is a valid seed
// mutated by a deterministic generator (bit flips, bytes, cuts, repeats, splices and
// dictionary tokens). A case fails on an exception, on a tool exit code other than 0, 1 or
// 2, or on an error without a message; a crash fails the binary. scripts/sanitize.sh runs it
// in the ASan + UBSan build with more iterations, where any report fails.
//   EMBEDDED_STEREO_FUZZ_ITERATIONS: inputs per reader (default 150)
//   EMBEDDED_STEREO_FUZZ_SEED: generator seed (default 1)
//   EMBEDDED_STEREO_FUZZ_DUMP: a folder; each input is written there (last_<reader>) before
//     it is read, so the one that brought a run down is left behind
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "../support/test_data.h"
#include "embedded_stereo/tools/camera_info_yaml.h"
#include "embedded_stereo/tools/disparity_file.h"
#include "embedded_stereo/tools/make_stereo_bag.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "embedded_stereo/tools/stereo_options.h"
#include "embedded_stereo/tools/text_file.h"
#include "tool_test_support.h"

namespace embedded_stereo {
namespace tools {
namespace {

using tool_testing::runTool;
using tool_testing::TemporaryFolder;

int envInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

int iterations() { return envInt("EMBEDDED_STEREO_FUZZ_ITERATIONS", 150); }

// Leaves `input` in $EMBEDDED_STEREO_FUZZ_DUMP/last_<reader>, if set.
void dump(const std::string& reader, const std::string& input) {
  const char* dir = std::getenv("EMBEDDED_STEREO_FUZZ_DUMP");
  if (dir && *dir) std::ofstream(std::string(dir) + "/last_" + reader, std::ios::binary) << input;
}

// Deterministic mutations of seed inputs.
class Mutator {
 public:
  Mutator(unsigned seed, std::vector<std::string> seeds, std::vector<std::string> dictionary)
      : rng_(seed), seeds_(std::move(seeds)), dictionary_(std::move(dictionary)) {}

  std::string next() {
    std::string s = seeds_[pick(seeds_.size())];
    const int operations = 1 + static_cast<int>(pick(8));
    for (int i = 0; i < operations; ++i) mutate(&s);
    return s;
  }

 private:
  size_t pick(size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  void mutate(std::string* s) {
    const size_t at = pick(s->size() + 1);
    switch (pick(8)) {
      case 0:  // flip a bit
        if (!s->empty()) (*s)[pick(s->size())] ^= static_cast<char>(1 << pick(8));
        break;
      case 1: {  // an interesting byte
        static const char bytes[] = {0, '\xff', '\x7f', '\x80', '\n', ':', '-', ' ', '9'};
        if (!s->empty()) (*s)[pick(s->size())] = bytes[pick(sizeof(bytes))];
        break;
      }
      case 2:  // cut a range
        s->erase(at, pick(64) + 1);
        break;
      case 3: {  // repeat a range
        const std::string part = s->substr(at, pick(64) + 1);
        s->insert(at, part);
        break;
      }
      case 4:  // a dictionary token
        s->insert(at, dictionary_[pick(dictionary_.size())]);
        break;
      case 5:  // truncate
        s->resize(at);
        break;
      case 6: {  // splice another seed in
        const std::string& other = seeds_[pick(seeds_.size())];
        const size_t from = pick(other.size() + 1);
        s->insert(at, other.substr(from, pick(128) + 1));
        break;
      }
      default: {  // a number in place of a digit run
        static const char* numbers[] = {"0", "-1", "1e309", "nan", ".nan", "-.inf", "4294967296",
                                        "99999999", "2147483648", "1e-320", "0x10", "3.5"};
        const size_t digit = s->find_first_of("0123456789", at);
        if (digit == std::string::npos) break;
        const size_t end = s->find_first_not_of("0123456789.", digit);
        s->replace(digit, end == std::string::npos ? std::string::npos : end - digit, numbers[pick(12)]);
      }
    }
  }

  std::mt19937 rng_;
  std::vector<std::string> seeds_, dictionary_;
};

const std::vector<std::string> kYamlTokens = {
    ": ", "\n", "- ", "[", "]", "{", "}", "---\n", "...\n", "&a ", "*a", "!!binary ", "!!int ",
    "? ", "|\n", ">\n", "\"", "'", "#", ",", "\t", "~", "null", "true", "off", "<<: *a\n",
    "data: [", "rows: 3\n", "cols: 99999\n", "window_size: ", "prefilter: ", "\x00"};

std::string fileText(const std::string& path) {
  std::string text;
  EXPECT_TRUE(readTextFile(path, "seed", &text).ok()) << path;
  return text;
}

void write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string encoded(const cv::Mat& image, const std::string& extension) {
  std::vector<uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes));
  return std::string(bytes.begin(), bytes.end());
}

bool cleanExit(int code) { return code == kExitOk || code == kExitFailure || code == kExitBadUsage; }

TEST(ToolReadersFuzz, OptionYaml) {
  const std::string dir = testing_support::sourceDir() + "/config/";
  Mutator m(envInt("EMBEDDED_STEREO_FUZZ_SEED", 1),
            {fileText(dir + "default.yaml"), fileText(dir + "dense.yaml"), fileText(dir + "sparse.yaml"),
             "window_size: 7\nsubpixel: \"off\"\n"},
            kYamlTokens);
  int accepted = 0;
  for (int i = 0; i < iterations(); ++i) {
    const std::string text = m.next();
    dump("option_yaml", text);
    StereoOptions options;
    Status s;
    EXPECT_NO_THROW(s = applyOptionsYaml(text, "fuzz.yaml", &options)) << text;
    EXPECT_TRUE(s.ok() || !s.message().empty());
    accepted += s.ok() && validate(options).ok();
  }
  std::printf("option YAML: %d of %d mutated files accepted\n", accepted, iterations());
}

TEST(ToolReadersFuzz, CalibrationYaml) {
  Mutator m(envInt("EMBEDDED_STEREO_FUZZ_SEED", 1) + 1,
            {toCameraInfoYaml(makeRectifiedCameraInfo(64, 48, 500, 31.5, 23.5, 0.0), "left"),
             toCameraInfoYaml(makeRectifiedCameraInfo(1282, 1110, 1000, 640.5, 554.5, 0.1), "right")},
            kYamlTokens);
  int accepted = 0;
  for (int i = 0; i < iterations(); ++i) {
    const std::string text = m.next();
    dump("calibration_yaml", text);
    sensor_msgs::CameraInfo info;
    std::string name;
    Status s;
    EXPECT_NO_THROW(s = parseCameraInfoYaml(text, "fuzz.yaml", &info, &name)) << text;
    EXPECT_TRUE(s.ok() || !s.message().empty());
    accepted += s.ok();
  }
  std::printf("calibration YAML: %d of %d mutated files accepted\n", accepted, iterations());
}

TEST(ToolReadersFuzz, DisparityFiles) {
  TemporaryFolder folder("disparity_fuzz");
  cv::Mat d(12, 17, CV_32FC1);
  cv::randu(d, 0.5, 60.0);
  d.at<float>(3, 4) = std::numeric_limits<float>::quiet_NaN();
  ASSERT_TRUE(writeDisparityFile(folder.file("seed.pfm"), d).ok());
  ASSERT_TRUE(writeDisparityFile(folder.file("seed.png"), d).ok());
  for (const char* extension : {".pfm", ".png"}) {
    Mutator m(envInt("EMBEDDED_STEREO_FUZZ_SEED", 1) + 2,
              {fileText(folder.file(std::string("seed") + extension))}, {"Pf\n", "PF\n", "\n", " ", "-1\n"});
    int accepted = 0;
    for (int i = 0; i < iterations(); ++i) {
      const std::string path = folder.file(std::string("fuzz") + extension);
      write(path, m.next());
      cv::Mat read;
      Status s;
      EXPECT_NO_THROW(s = readDisparityFile(path, &read));
      EXPECT_TRUE(s.ok() || !s.message().empty());
      if (s.ok()) {
        EXPECT_EQ(read.type(), CV_32FC1);
      }
      accepted += s.ok();
    }
    std::printf("disparity %s: %d of %d mutated files accepted\n", extension, accepted, iterations());
  }
}

TEST(ToolReadersFuzz, StereoMatchInputs) {
  TemporaryFolder folder("stereo_match_fuzz");
  const cv::Mat left = testing_support::randomImage(32, 48, CV_8UC1, 5);
  const cv::Mat right = testing_support::randomImage(32, 48, CV_8UC1, 6);
  ASSERT_TRUE(cv::imwrite(folder.file("right.png"), right));
  cv::Mat colour;
  cv::cvtColor(left, colour, cv::COLOR_GRAY2BGR);
  Mutator images(envInt("EMBEDDED_STEREO_FUZZ_SEED", 1) + 3,
                 {encoded(left, ".png"), encoded(colour, ".png"), encoded(left, ".pgm"), encoded(colour, ".bmp")},
                 {"\x89PNG", "IHDR", "IDAT", "P5\n", "BM", "\n", "65535"});
  Mutator configs(envInt("EMBEDDED_STEREO_FUZZ_SEED", 1) + 4,
                  {fileText(testing_support::sourceDir() + "/config/default.yaml")}, kYamlTokens);
  int exits[3] = {0, 0, 0};
  for (int i = 0; i < iterations(); ++i) {
    const std::string image = folder.file(i % 3 == 0 ? "left.bmp" : i % 3 == 1 ? "left.pgm" : "left.png");
    write(image, images.next());
    write(folder.file("config.yaml"), configs.next());
    std::vector<std::string> args = {"--left", image, "--right", folder.file("right.png"),
                                     "--disparity-range", "16", "--output", folder.file("d.pfm")};
    if (i % 2) args.insert(args.end(), {"--config", folder.file("config.yaml"), "--disparity-range", "16"});
    tool_testing::ToolRun run;
    EXPECT_NO_THROW(run = runTool(&runStereoMatch, "stereo_match", args));
    EXPECT_TRUE(cleanExit(run.exit_code)) << "exit " << run.exit_code << ": " << run.err;
    if (run.exit_code != kExitOk) {
      EXPECT_NE(run.err.find("stereo_match: "), std::string::npos) << run.err;
    }
    if (cleanExit(run.exit_code)) ++exits[run.exit_code];
  }
  std::printf("stereo_match: %d runs exited 0, %d exited 1, %d exited 2\n", exits[0], exits[1], exits[2]);
}

TEST(ToolReadersFuzz, MakeStereoBagInputs) {
  TemporaryFolder folder("make_stereo_bag_fuzz");
  const cv::Mat image = testing_support::randomImage(48, 64, CV_8UC1, 9);
  ASSERT_TRUE(cv::imwrite(folder.file("l.png"), image));
  ASSERT_TRUE(cv::imwrite(folder.file("r.png"), image));
  Mutator calibrations(envInt("EMBEDDED_STEREO_FUZZ_SEED", 1) + 5,
                       {toCameraInfoYaml(makeRectifiedCameraInfo(64, 48, 500, 31.5, 23.5, 0.0), "left"),
                        toCameraInfoYaml(makeRectifiedCameraInfo(64, 48, 500, 31.5, 23.5, 0.1), "right")},
                       kYamlTokens);
  Mutator lists(envInt("EMBEDDED_STEREO_FUZZ_SEED", 1) + 6, {"# pairs\nl.png r.png\nl.png r.png\n"},
                {" ", "\n", "#", "/", "..", "l.png", "\x00"});
  const std::string right_yaml = toCameraInfoYaml(makeRectifiedCameraInfo(64, 48, 500, 31.5, 23.5, 0.1), "right");
  int exits[3] = {0, 0, 0};
  const int runs = std::max(1, iterations() / 3);  // each run writes a bag
  for (int i = 0; i < runs; ++i) {
    write(folder.file("left.yaml"), calibrations.next());
    write(folder.file("right.yaml"), i % 2 ? calibrations.next() : right_yaml);
    write(folder.file("pairs.txt"), lists.next());
    tool_testing::ToolRun run;
    EXPECT_NO_THROW(run = runTool(&runMakeStereoBag, "make_stereo_bag",
                                  {"--list", folder.file("pairs.txt"), "--left-info", folder.file("left.yaml"),
                                   "--right-info", folder.file("right.yaml"), "--output", folder.file("x.bag")}));
    EXPECT_TRUE(cleanExit(run.exit_code)) << "exit " << run.exit_code << ": " << run.err;
    if (cleanExit(run.exit_code)) ++exits[run.exit_code];
  }
  std::printf("make_stereo_bag: %d runs exited 0, %d exited 1, %d exited 2\n", exits[0], exits[1], exits[2]);
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
