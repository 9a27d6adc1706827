// dynamic_reconfigure configs -> core options: defaults agree with the core's, names parse,
// invalid values are refused with the reason and never adjusted.
#include <gtest/gtest.h>

#include "embedded_stereo/ros/config_conversion.h"

namespace embedded_stereo {
namespace {

TEST(ConfigConversion, DisparityDefaultsAreTheCoreDefaults) {
  MatcherOptions options;
  options.window_size = 0;  // overwritten
  ASSERT_TRUE(toMatcherOptions(DisparityConfig::__getDefault__(), &options).ok());
  const MatcherOptions core;
  EXPECT_EQ(options.window_size, core.window_size);
  EXPECT_EQ(options.min_disparity, core.min_disparity);
  EXPECT_EQ(options.disparity_range, core.disparity_range);
  EXPECT_EQ(options.prefilter, core.prefilter);
  EXPECT_EQ(options.prefilter_cap, core.prefilter_cap);
  EXPECT_EQ(options.subpixel, core.subpixel);
  EXPECT_EQ(options.threads, core.threads);
}

TEST(ConfigConversion, ParsesPrefilterAndSubpixelNames) {
  DisparityConfig config = DisparityConfig::__getDefault__();
  config.prefilter = "xsobel";
  config.subpixel = "parabola";
  config.min_disparity = -8;
  config.disparity_range = 37;
  MatcherOptions options;
  ASSERT_TRUE(toMatcherOptions(config, &options).ok());
  EXPECT_EQ(options.prefilter, Prefilter::kSobelX);
  EXPECT_EQ(options.subpixel, Subpixel::kParabola);
  EXPECT_EQ(options.min_disparity, -8);
  EXPECT_EQ(options.disparity_range, 37);
}

TEST(ConfigConversion, EvenWindowIsRefusedNotAdjusted) {
  DisparityConfig config = DisparityConfig::__getDefault__();
  config.window_size = 8;
  MatcherOptions options;
  options.window_size = 11;
  const Status status = toMatcherOptions(config, &options);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("window_size"), std::string::npos) << status.message();
  EXPECT_EQ(options.window_size, 11);  // unchanged
}

TEST(ConfigConversion, UnknownPrefilterIsRefused) {
  DisparityConfig config = DisparityConfig::__getDefault__();
  config.prefilter = "median";
  MatcherOptions options;
  EXPECT_FALSE(toMatcherOptions(config, &options).ok());
}

TEST(ConfigConversion, EvidenceRequestFollowsTheSwitches) {
  DisparityConfig config = DisparityConfig::__getDefault__();
  EXPECT_FALSE(toEvidenceRequest(config).texture);
  config.evidence_texture = true;
  config.evidence_small_window = true;
  EXPECT_TRUE(toEvidenceRequest(config).texture);
  EXPECT_TRUE(toEvidenceRequest(config).small_window);
}

TEST(ConfigConversion, ConfidenceDefaultsAreTheCoreDefaults) {
  ConfidenceOptions options;
  ASSERT_TRUE(toConfidenceOptions(ConfidenceFilterConfig::__getDefault__(), &options).ok());
  const ConfidenceOptions core;
  EXPECT_EQ(options.left_right_check, core.left_right_check);
  EXPECT_EQ(options.left_right_max_diff, core.left_right_max_diff);
  EXPECT_EQ(options.uniqueness_check, core.uniqueness_check);
  EXPECT_DOUBLE_EQ(options.uniqueness_ratio, core.uniqueness_ratio);
  EXPECT_EQ(options.cost_threshold_check, core.cost_threshold_check);
  EXPECT_DOUBLE_EQ(options.cost_low, core.cost_low);
  EXPECT_DOUBLE_EQ(options.cost_high, core.cost_high);
  EXPECT_EQ(options.multi_window_check, core.multi_window_check);
  EXPECT_EQ(options.multi_window_max_diff, core.multi_window_max_diff);
  EXPECT_EQ(options.second_best_check, core.second_best_check);
  EXPECT_EQ(options.second_best_max_distance, core.second_best_max_distance);
  EXPECT_EQ(options.texture_check, core.texture_check);
  EXPECT_DOUBLE_EQ(options.texture_threshold, core.texture_threshold);
  EXPECT_EQ(options.speckle_check, core.speckle_check);
  EXPECT_EQ(options.speckle_size, core.speckle_size);
  EXPECT_DOUBLE_EQ(options.speckle_range, core.speckle_range);
  EXPECT_DOUBLE_EQ(options.min_confidence, core.min_confidence);
  EXPECT_EQ(options.fill, core.fill);
  EXPECT_EQ(options.fill_window_size, core.fill_window_size);
}

TEST(ConfigConversion, InvalidConfidenceValuesAreRefused) {
  ConfidenceFilterConfig config = ConfidenceFilterConfig::__getDefault__();
  config.cost_low = 10.0;
  config.cost_high = 5.0;
  ConfidenceOptions options;
  EXPECT_FALSE(toConfidenceOptions(config, &options).ok());
  config = ConfidenceFilterConfig::__getDefault__();
  config.fill = "zero";
  EXPECT_FALSE(toConfidenceOptions(config, &options).ok());
  config = ConfidenceFilterConfig::__getDefault__();
  config.fill = "weighted";
  config.left_right_max_diff = 3;
  ASSERT_TRUE(toConfidenceOptions(config, &options).ok());
  EXPECT_EQ(options.fill, FillStrategy::kWeighted);
  EXPECT_EQ(options.left_right_max_diff, 3);
}

}  // namespace
}  // namespace embedded_stereo
