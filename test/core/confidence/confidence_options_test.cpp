// ConfidenceOptions validation and the fill strategy names.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "embedded_stereo/core/confidence/confidence_methods.h"
#include "embedded_stereo/core/confidence_options.h"

namespace embedded_stereo {
namespace {

TEST(ConfidenceOptions, DefaultsAreValid) {
  const Status s = validate(ConfidenceOptions{});
  EXPECT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(ConfidenceOptions{}.fill, FillStrategy::kInvalidate);
}

struct BadOption {
  const char* field;
  std::function<void(ConfidenceOptions*)> spoil;
};

TEST(ConfidenceOptions, BadValuesAreRefusedNamingTheField) {
  const std::vector<BadOption> cases = {
      {"left_right_max_diff", [](ConfidenceOptions* o) { o->left_right_max_diff = -1; }},
      {"left_right_max_diff", [](ConfidenceOptions* o) { o->left_right_max_diff = 65; }},
      {"uniqueness_ratio", [](ConfidenceOptions* o) { o->uniqueness_ratio = -0.1; }},
      {"uniqueness_ratio", [](ConfidenceOptions* o) { o->uniqueness_ratio = std::nan(""); }},
      {"cost_low", [](ConfidenceOptions* o) { o->cost_low = -1; }},
      {"cost_high", [](ConfidenceOptions* o) { o->cost_high = 70000; }},
      {"cost_low", [](ConfidenceOptions* o) { o->cost_low = 20, o->cost_high = 10; }},
      {"multi_window_max_diff", [](ConfidenceOptions* o) { o->multi_window_max_diff = 100; }},
      {"second_best_max_distance", [](ConfidenceOptions* o) { o->second_best_max_distance = -2; }},
      {"texture_threshold", [](ConfidenceOptions* o) { o->texture_threshold = -1; }},
      {"texture_threshold", [](ConfidenceOptions* o) { o->texture_threshold = INFINITY; }},
      {"speckle_size", [](ConfidenceOptions* o) { o->speckle_size = 0; }},
      {"speckle_range", [](ConfidenceOptions* o) { o->speckle_range = -0.5; }},
      {"min_confidence", [](ConfidenceOptions* o) { o->min_confidence = 1.5; }},
      {"fill", [](ConfidenceOptions* o) { o->fill = static_cast<FillStrategy>(42); }},
      {"fill_window_size", [](ConfidenceOptions* o) { o->fill_window_size = 4; }},
      {"fill_window_size", [](ConfidenceOptions* o) { o->fill_window_size = 33; }},
  };
  for (const BadOption& c : cases) {
    ConfidenceOptions o;
    c.spoil(&o);
    const Status s = validate(o);
    ASSERT_FALSE(s.ok()) << c.field;
    EXPECT_NE(s.message().find(c.field), std::string::npos) << s.message();
  }
}

TEST(ConfidenceOptions, EdgesOfTheRangesAreAccepted) {
  ConfidenceOptions o;
  o.left_right_max_diff = 64;
  o.uniqueness_ratio = 10;
  o.cost_low = o.cost_high = 65535;
  o.min_confidence = 1;
  o.speckle_range = 0;
  o.fill_window_size = 31;
  EXPECT_TRUE(validate(o).ok()) << validate(o).message();
}

TEST(FillStrategy, NamesRoundTrip) {
  const std::vector<std::string> names = {"invalidate", "previous", "nearest",
                                          "nearest_diagonal", "weighted", "background"};
  for (const std::string& name : names) {
    FillStrategy f = FillStrategy::kInvalidate;
    ASSERT_TRUE(parseFillStrategy(name, &f).ok()) << name;
    EXPECT_EQ(toString(f), name);
  }
  FillStrategy f = FillStrategy::kNearest;
  const Status s = parseFillStrategy("Nearest", &f);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("nearest_diagonal"), std::string::npos) << s.message();
  EXPECT_EQ(f, FillStrategy::kNearest);  // untouched on error
}

TEST(ConfidenceMethods, OnlyMethodSwitchesExactlyOneOn) {
  ConfidenceOptions base;
  base.texture_threshold = 7;
  for (const std::string& method : confidenceMethodNames()) {
    ConfidenceOptions o;
    ASSERT_TRUE(onlyMethod(method, base, &o).ok()) << method;
    const int on = o.cost_threshold_check + o.texture_check + o.uniqueness_check +
                   o.second_best_check + o.multi_window_check + o.left_right_check +
                   o.speckle_check;
    EXPECT_EQ(on, 1) << method;
    EXPECT_EQ(o.texture_threshold, 7);
  }
  ConfidenceOptions o;
  EXPECT_FALSE(onlyMethod("sgbm", base, &o).ok());
}

}  // namespace
}  // namespace embedded_stereo
