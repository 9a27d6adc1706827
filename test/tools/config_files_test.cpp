// Every shipped config/*.yaml goes through the one option parser and validates; default.yaml
// is complete and equals the core defaults and the dynamic_reconfigure defaults; the launch
// file exposes every option as an argument.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "../support/test_data.h"
#include "embedded_stereo/core/rectification/affine_correction.h"
#include "embedded_stereo/ros/config_conversion.h"
#include "embedded_stereo/tools/stereo_options.h"

namespace embedded_stereo {
namespace tools {
namespace {

std::string sourceFile(const std::string& relative) {
  return testing_support::sourceDir() + "/" + relative;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ConfigFilesTest, EveryShippedYamlParsesAndValidates) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(sourceFile("config"))) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename().string().rfind("affine_", 0) == 0) {  // affine corrections
      AffineCorrection correction;
      const Status read = readAffineCorrection(entry.path().string(), &correction);
      EXPECT_TRUE(read.ok()) << entry.path() << ": " << read.message();
      ++checked;
      continue;
    }
    StereoOptions options;
    const Status loaded = loadOptionsYamlFile(entry.path().string(), &options);
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    const Status valid = validate(options);
    EXPECT_TRUE(valid.ok()) << entry.path() << ": " << valid.message();
    ++checked;
  }
  EXPECT_GE(checked, 2) << "config/default.yaml and config/aloe.yaml at least";
}

TEST(ConfigFilesTest, DefaultYamlSetsEveryOptionToTheCoreDefault) {
  const std::string path = sourceFile("config/default.yaml");
  const YAML::Node root = YAML::LoadFile(path);
  for (const OptionField& f : optionFields()) {
    EXPECT_TRUE(root[f.name]) << "config/default.yaml lacks '" << f.name << "'";
  }
  StereoOptions loaded;
  // Start from non-defaults so that a key the file skips would show.
  setRawMatching(&loaded);
  loaded.matcher.window_size = 3;
  ASSERT_TRUE(loadOptionsYamlFile(path, &loaded).ok());
  const StereoOptions defaults;
  for (const OptionField& f : optionFields()) {
    EXPECT_EQ(f.get(loaded), f.get(defaults)) << f.name;
  }
}

// The nodelets start from the dynamic_reconfigure defaults when no YAML is loaded: those must
// be the core defaults too.
TEST(ConfigFilesTest, DynamicReconfigureDefaultsEqualTheCoreDefaults) {
  StereoOptions from_cfg;
  ASSERT_TRUE(toMatcherOptions(DisparityConfig::__getDefault__(), &from_cfg.matcher).ok());
  ASSERT_TRUE(toConfidenceOptions(ConfidenceFilterConfig::__getDefault__(), &from_cfg.confidence).ok());
  const StereoOptions defaults;
  for (const OptionField& f : optionFields()) {
    EXPECT_EQ(f.get(from_cfg), f.get(defaults)) << f.name;
  }
}

TEST(ConfigFilesTest, PipelineLaunchHasAnOverridingArgumentPerOption) {
  const std::string launch = readText(sourceFile("launch/pipeline.launch"));
  ASSERT_FALSE(launch.empty());
  for (const OptionField& f : optionFields()) {
    EXPECT_NE(launch.find("<arg name=\"" + f.name + "\" default=\"\"/>"), std::string::npos)
        << "pipeline.launch lacks the argument " << f.name;
    EXPECT_NE(launch.find("name=\"" + f.name + "\" value=\"$(arg " + f.name + ")\""),
              std::string::npos)
        << "pipeline.launch does not pass " << f.name << " to its nodelet";
  }
  EXPECT_TRUE(std::filesystem::exists(sourceFile("config/stereo.rviz")));
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
