// dynamic_reconfigure configs -> core options: defaults agree with the core's, names parse,
// invalid values are refused with the reason and never adjusted.
#include <functional>
#include <string>
#include <vector>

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
  EXPECT_EQ(options.cost, core.cost);
  EXPECT_EQ(options.aggregation, core.aggregation);
  EXPECT_EQ(options.census_width, core.census_width);
  EXPECT_EQ(options.census_height, core.census_height);
  EXPECT_EQ(options.sgm_p1, core.sgm_p1);
  EXPECT_EQ(options.sgm_p2, core.sgm_p2);
  EXPECT_EQ(options.sgm_p2_gradient, core.sgm_p2_gradient);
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

TEST(ConfigConversion, ParsesCostAggregationAndTheirParameters) {
  DisparityConfig config = DisparityConfig::__getDefault__();
  config.cost = "census_sad";
  config.aggregation = "sgm8";
  config.window_size = 1;  // allowed with a census cost or semi-global aggregation
  config.census_width = 7;
  config.census_height = 9;
  config.sgm_p1 = 5;
  config.sgm_p2 = 120;
  config.sgm_p2_gradient = 16;
  MatcherOptions options;
  const Status status = toMatcherOptions(config, &options);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_EQ(options.cost, MatchingCost::kCensusSad);
  EXPECT_EQ(options.aggregation, Aggregation::kSgm8);
  EXPECT_EQ(options.window_size, 1);
  EXPECT_EQ(options.census_width, 7);
  EXPECT_EQ(options.census_height, 9);
  EXPECT_EQ(options.sgm_p1, 5);
  EXPECT_EQ(options.sgm_p2, 120);
  EXPECT_EQ(options.sgm_p2_gradient, 16);
  config.cost = "census";
  config.aggregation = "sgm4";
  ASSERT_TRUE(toMatcherOptions(config, &options).ok());
  EXPECT_EQ(options.cost, MatchingCost::kCensus);
  EXPECT_EQ(options.aggregation, Aggregation::kSgm4);
}

TEST(ConfigConversion, InvalidCostAggregationValuesAreRefusedNotAdjusted) {
  struct Case {
    const char* what;
    std::function<void(DisparityConfig*)> change;
    const char* expect;  // in the message
  };
  const std::vector<Case> cases = {
      {"unknown cost", [](DisparityConfig* c) { c->cost = "ncc"; }, "cost"},
      {"unknown aggregation", [](DisparityConfig* c) { c->aggregation = "sgm16"; }, "aggregation"},
      {"window 1 with SAD over the window", [](DisparityConfig* c) { c->window_size = 1; },
       "window_size"},
      {"even census width",
       [](DisparityConfig* c) { c->cost = "census"; c->census_width = 8; }, "census"},
      {"census 9x9 (81 > 65 pixels)",
       [](DisparityConfig* c) { c->cost = "census"; c->census_height = 9; }, "census"},
      {"p1 = p2", [](DisparityConfig* c) { c->sgm_p1 = 96; }, "sgm_p1"},
      {"p2 above 8191", [](DisparityConfig* c) { c->sgm_p2 = 8192; }, "sgm_p2"},
      {"negative p1", [](DisparityConfig* c) { c->sgm_p1 = -1; }, "sgm_p1"},
      {"gradient above 255", [](DisparityConfig* c) { c->sgm_p2_gradient = 256; },
       "sgm_p2_gradient"},
  };
  for (const Case& c : cases) {
    DisparityConfig config = DisparityConfig::__getDefault__();
    c.change(&config);
    MatcherOptions options;
    options.census_width = 3;  // must stay as it was
    const Status status = toMatcherOptions(config, &options);
    ASSERT_FALSE(status.ok()) << c.what;
    EXPECT_NE(status.message().find(c.expect), std::string::npos)
        << c.what << ": " << status.message();
    EXPECT_EQ(options.census_width, 3) << c.what;
    EXPECT_EQ(options.cost, MatchingCost::kSad) << c.what;
  }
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
