// The option table: flag names, scalar parsing, YAML, override order and bad values.
#include "embedded_stereo/tools/stereo_options.h"

#include <set>

#include <gtest/gtest.h>

namespace embedded_stereo {
namespace tools {
namespace {

TEST(StereoOptionsTest, FlagNamesUseDashes) {
  EXPECT_EQ(flagName("window_size"), "window-size");
  EXPECT_EQ(flagName("left_right_max_diff"), "left-right-max-diff");
  EXPECT_EQ(flagName("prefilter"), "prefilter");
}

TEST(StereoOptionsTest, TableNamesAreUniqueAndCoverTheMainParameters) {
  std::set<std::string> names;
  for (const OptionField& f : optionFields()) {
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate " << f.name;
    EXPECT_FALSE(f.help.empty()) << f.name;
  }
  for (const char* n : {"window_size", "min_disparity", "disparity_range", "prefilter",
                        "prefilter_cap", "subpixel", "threads", "left_right_check",
                        "left_right_max_diff", "uniqueness_check", "uniqueness_ratio",
                        "cost_threshold_check", "cost_low", "cost_high", "cost", "aggregation",
                        "census_width", "census_height", "sgm_p1", "sgm_p2", "sgm_p2_gradient"}) {
    EXPECT_NE(findOptionField(n), nullptr) << n;
  }
  EXPECT_EQ(findOptionField("no_such_option"), nullptr);
}

// Every row prints what it parses: get -> set on fresh options gives the same text.
TEST(StereoOptionsTest, EveryFieldRoundTripsThroughText) {
  StereoOptions changed;
  changed.matcher.window_size = 15;
  changed.matcher.min_disparity = -7;
  changed.matcher.prefilter = Prefilter::kSobelX;
  changed.matcher.subpixel = Subpixel::kParabola;
  changed.matcher.cost = MatchingCost::kCensusSad;
  changed.matcher.aggregation = Aggregation::kSgm4;
  changed.matcher.census_width = 7;
  changed.matcher.census_height = 5;
  changed.matcher.sgm_p1 = 3;
  changed.matcher.sgm_p2 = 200;
  changed.matcher.sgm_p2_gradient = 12;
  changed.confidence.left_right_check = false;
  changed.confidence.uniqueness_ratio = 0.3;
  changed.confidence.cost_high = 17.25;
  for (const OptionField& f : optionFields()) {
    StereoOptions fresh;
    ASSERT_TRUE(f.set(f.get(changed), &fresh).ok()) << f.name << " = " << f.get(changed);
    EXPECT_EQ(f.get(fresh), f.get(changed)) << f.name;
  }
}

TEST(StereoOptionsTest, SetsEachKindOfValue) {
  StereoOptions o;
  ASSERT_TRUE(setOption("window_size", "11", &o).ok());
  ASSERT_TRUE(setOption("min_disparity", "-16", &o).ok());
  ASSERT_TRUE(setOption("left_right_check", "false", &o).ok());
  ASSERT_TRUE(setOption("uniqueness_check", "True", &o).ok());
  ASSERT_TRUE(setOption("uniqueness_ratio", "2.5e-1", &o).ok());
  ASSERT_TRUE(setOption("prefilter", "gaussian", &o).ok());
  ASSERT_TRUE(setOption("subpixel", "off", &o).ok());
  EXPECT_EQ(o.matcher.window_size, 11);
  EXPECT_EQ(o.matcher.min_disparity, -16);
  EXPECT_FALSE(o.confidence.left_right_check);
  EXPECT_TRUE(o.confidence.uniqueness_check);
  EXPECT_DOUBLE_EQ(o.confidence.uniqueness_ratio, 0.25);
  EXPECT_EQ(o.matcher.prefilter, Prefilter::kGaussian);
  EXPECT_EQ(o.matcher.subpixel, Subpixel::kOff);
}

TEST(StereoOptionsTest, SetsCostAggregationAndTheirParameters) {
  StereoOptions o;
  EXPECT_EQ(findOptionField("cost")->get(o), "sad");
  EXPECT_EQ(findOptionField("aggregation")->get(o), "window");
  ASSERT_TRUE(setOption("cost", "census", &o).ok());
  ASSERT_TRUE(setOption("aggregation", "sgm8", &o).ok());
  ASSERT_TRUE(setOption("window_size", "1", &o).ok());
  ASSERT_TRUE(setOption("census_width", "7", &o).ok());
  ASSERT_TRUE(setOption("census_height", "9", &o).ok());
  ASSERT_TRUE(setOption("sgm_p1", "10", &o).ok());
  ASSERT_TRUE(setOption("sgm_p2", "150", &o).ok());
  ASSERT_TRUE(setOption("sgm_p2_gradient", "20", &o).ok());
  EXPECT_EQ(o.matcher.cost, MatchingCost::kCensus);
  EXPECT_EQ(o.matcher.aggregation, Aggregation::kSgm8);
  EXPECT_EQ(o.matcher.census_width, 7);
  EXPECT_EQ(o.matcher.census_height, 9);
  EXPECT_EQ(o.matcher.sgm_p1, 10);
  EXPECT_EQ(o.matcher.sgm_p2, 150);
  EXPECT_EQ(o.matcher.sgm_p2_gradient, 20);
  EXPECT_TRUE(validate(o).ok()) << validate(o).message();
  ASSERT_TRUE(setOption("cost", "census_sad", &o).ok());
  EXPECT_EQ(o.matcher.cost, MatchingCost::kCensusSad);
  ASSERT_TRUE(setOption("aggregation", "sgm4", &o).ok());
  EXPECT_EQ(o.matcher.aggregation, Aggregation::kSgm4);
  ASSERT_TRUE(setOption("aggregation", "window", &o).ok());
  EXPECT_EQ(o.matcher.aggregation, Aggregation::kWindow);
  // The flags are the table's names with dashes.
  EXPECT_EQ(flagName("sgm_p2_gradient"), "sgm-p2-gradient");
  EXPECT_EQ(flagName("census_width"), "census-width");
}

TEST(StereoOptionsTest, RefusesValuesOfTheWrongTypeAndNamesTheOption) {
  StereoOptions o;
  const StereoOptions before = o;
  for (const auto& bad : std::vector<std::pair<std::string, std::string>>{
           {"window_size", "nine"}, {"window_size", "9.5"}, {"window_size", ""},
           {"window_size", "99999999999"}, {"left_right_check", "yes"},
           {"left_right_check", "1"}, {"uniqueness_ratio", "abc"}, {"uniqueness_ratio", "nan"},
           {"cost_high", "inf"}, {"prefilter", "median"}, {"subpixel", "cubic"},
           {"cost", "ncc"}, {"cost", "SAD"}, {"aggregation", "sgm16"}, {"census_width", "7x9"},
           {"sgm_p1", "1.5"}, {"sgm_p2", ""}, {"sgm_p2_gradient", "fixed"}}) {
    const Status s = setOption(bad.first, bad.second, &o);
    EXPECT_FALSE(s.ok()) << bad.first << " = '" << bad.second << "'";
    EXPECT_NE(s.message().find(bad.first), std::string::npos) << s.message();
  }
  EXPECT_FALSE(setOption("window", "9", &o).ok());
  EXPECT_EQ(toYaml(o), toYaml(before));
}

TEST(StereoOptionsTest, RangesAreCheckedByValidateNotBySet) {
  StereoOptions o;
  ASSERT_TRUE(setOption("window_size", "8", &o).ok());
  const Status s = validate(o);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("window_size"), std::string::npos) << s.message();
  o = StereoOptions();
  ASSERT_TRUE(setOption("uniqueness_ratio", "-1", &o).ok());
  EXPECT_FALSE(validate(o).ok());
  EXPECT_TRUE(validate(StereoOptions()).ok());
  // The new matcher options: set takes any integer, validate() names the field.
  for (const auto& bad : std::vector<std::pair<std::string, std::string>>{
           {"sgm_p1", "96"}, {"sgm_p2", "9000"}, {"sgm_p2_gradient", "256"},
           {"window_size", "1"}}) {
    o = StereoOptions();
    ASSERT_TRUE(setOption(bad.first, bad.second, &o).ok()) << bad.first;
    const Status v = validate(o);
    EXPECT_FALSE(v.ok()) << bad.first << " = " << bad.second;
    EXPECT_NE(v.message().find(bad.first), std::string::npos) << v.message();
  }
  o = StereoOptions();
  ASSERT_TRUE(setOption("cost", "census", &o).ok());
  ASSERT_TRUE(setOption("census_height", "4", &o).ok());
  EXPECT_NE(validate(o).message().find("census"), std::string::npos) << validate(o).message();
}

TEST(StereoOptionsTest, AppliesFlatYaml) {
  StereoOptions o;
  ASSERT_TRUE(applyOptionsYaml("window_size: 5\nprefilter: log\nleft_right_check: false\n"
                               "uniqueness_ratio: .5  # comment\n",
                               "test.yaml", &o).ok());
  EXPECT_EQ(o.matcher.window_size, 5);
  EXPECT_EQ(o.matcher.prefilter, Prefilter::kLoG);
  ASSERT_TRUE(applyOptionsYaml("cost: census_sad\naggregation: sgm4\ncensus_width: 5\n"
                               "census_height: 5\nsgm_p1: 4\nsgm_p2: 64\nsgm_p2_gradient: 8\n",
                               "sgm.yaml", &o).ok());
  EXPECT_EQ(o.matcher.cost, MatchingCost::kCensusSad);
  EXPECT_EQ(o.matcher.aggregation, Aggregation::kSgm4);
  EXPECT_EQ(o.matcher.census_width, 5);
  EXPECT_EQ(o.matcher.census_height, 5);
  EXPECT_EQ(o.matcher.sgm_p1, 4);
  EXPECT_EQ(o.matcher.sgm_p2, 64);
  EXPECT_EQ(o.matcher.sgm_p2_gradient, 8);
  EXPECT_FALSE(o.confidence.left_right_check);
  EXPECT_DOUBLE_EQ(o.confidence.uniqueness_ratio, 0.5);
  // Untouched keys keep their values.
  EXPECT_EQ(o.matcher.disparity_range, StereoOptions().matcher.disparity_range);
}

TEST(StereoOptionsTest, EmptyYamlChangesNothingAndPipelineKeysAreAccepted) {
  StereoOptions o;
  ASSERT_TRUE(applyOptionsYaml("", "empty.yaml", &o).ok());
  ASSERT_TRUE(applyOptionsYaml("# only a comment\n", "comment.yaml", &o).ok());
  ASSERT_TRUE(applyOptionsYaml("approximate_sync: true\nqueue_size: 5\nbackend: embedded_stereo/cpu\n",
                               "pipeline.yaml", &o).ok());
  EXPECT_EQ(toYaml(o), toYaml(StereoOptions()));
}

TEST(StereoOptionsTest, BadYamlIsAnErrorNamingTheFileAndKeyAndChangesNothing) {
  StereoOptions o;
  const std::string before = toYaml(o);
  struct Case { const char* text; const char* expect; };
  for (const Case& c : {Case{"window_sise: 9\n", "window_sise"},
                        Case{"window_size: 7\nwindow_size_x: 3\n", "window_size_x"},
                        Case{"window_size: [3, 5]\n", "window_size"},
                        Case{"window_size: nine\n", "window_size"},
                        Case{"- window_size\n", "map"},
                        Case{"window_size: 9\n  bad: indentation: here\n", "YAML"},
                        Case{"matcher:\n  window_size: 9\n", "matcher"}}) {
    const Status s = applyOptionsYaml(c.text, "my.yaml", &o);
    EXPECT_FALSE(s.ok()) << c.text;
    EXPECT_NE(s.message().find("my.yaml"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(c.expect), std::string::npos) << s.message();
    EXPECT_EQ(toYaml(o), before) << "a failing file must not change the options: " << c.text;
  }
  EXPECT_FALSE(loadOptionsYamlFile("/nonexistent/options.yaml", &o).ok());
}

// Issue 7: a multi-document file used its first document silently; the fuzz run found that
// Debian's yaml-cpp 0.7 loops allocating on a stray top-level ',' in YAML::LoadAll (and that
// YAML::Load reads it as an empty file). All are refused, quickly.
TEST(StereoOptionsTest, MultipleDocumentsAndUnreadableYamlAreRefused) {
  StereoOptions o;
  const std::string before = toYaml(o);
  struct Case { const char* text; const char* expect; };
  for (const Case& c : {Case{"window_size: 7\n---\nwindow_size: 11\n", "holds 2 YAML documents"},
                        Case{"---\na: 1\n---\nb: 2\n---\nc: 3\n", "holds 3 or more YAML documents"},
                        Case{",\n", "not valid YAML"},
                        Case{", a\"b\"\n", "not valid YAML"},
                        Case{"window_size: 9\n, flags --con\"off\"\n", "YAML"}}) {
    const Status s = applyOptionsYaml(c.text, "my.yaml", &o);
    EXPECT_FALSE(s.ok()) << c.text;
    EXPECT_NE(s.message().find(c.expect), std::string::npos) << s.message();
    EXPECT_EQ(toYaml(o), before) << c.text;
  }
  EXPECT_TRUE(applyOptionsYaml("---\nwindow_size: 7\n...\n", "one.yaml", &o).ok());
  EXPECT_EQ(o.matcher.window_size, 7);
}

// rosparam (PyYAML, YAML 1.1) loads a bare off as false: the shared YAML must quote it.
TEST(StereoOptionsTest, BareYaml11BooleanWordsMustBeQuoted) {
  StereoOptions o;
  const Status s = applyOptionsYaml("subpixel: off\n", "q.yaml", &o);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("quote"), std::string::npos) << s.message();
  ASSERT_TRUE(applyOptionsYaml("subpixel: \"off\"\n", "q.yaml", &o).ok());
  EXPECT_EQ(o.matcher.subpixel, Subpixel::kOff);
  EXPECT_FALSE(applyOptionsYaml("left_right_check: yes\n", "q.yaml", &o).ok());
}

TEST(StereoOptionsTest, LaterSourcesOverrideEarlierOnes) {
  StereoOptions o;
  ASSERT_TRUE(setOption("window_size", "3", &o).ok());
  ASSERT_TRUE(applyOptionsYaml("window_size: 5\ndisparity_range: 32\n", "a.yaml", &o).ok());
  ASSERT_TRUE(setOption("window_size", "7", &o).ok());
  EXPECT_EQ(o.matcher.window_size, 7);
  EXPECT_EQ(o.matcher.disparity_range, 32);
}

TEST(StereoOptionsTest, ToYamlReadsBackToTheSameOptions) {
  StereoOptions o;
  o.matcher.window_size = 13;
  o.matcher.disparity_range = 100;
  o.matcher.subpixel = Subpixel::kOff;
  o.confidence.uniqueness_ratio = 0.1;
  o.confidence.cost_threshold_check = true;
  o.confidence.cost_low = 128.0 / 49.0;
  o.matcher.cost = MatchingCost::kCensus;
  o.matcher.aggregation = Aggregation::kSgm8;
  o.matcher.sgm_p2_gradient = 30;
  StereoOptions read;
  ASSERT_TRUE(applyOptionsYaml(toYaml(o), "dump", &read).ok());
  EXPECT_EQ(toYaml(read), toYaml(o));
  EXPECT_EQ(read.confidence.cost_low, o.confidence.cost_low);  // exact, not rounded
  EXPECT_EQ(read.matcher.cost, MatchingCost::kCensus);
  EXPECT_EQ(read.matcher.aggregation, Aggregation::kSgm8);
  EXPECT_EQ(read.matcher.sgm_p2_gradient, 30);
}

TEST(StereoOptionsTest, RawMatchingSwitchesOffPrefilterSubpixelAndChecks) {
  StereoOptions o;
  o.matcher.prefilter = Prefilter::kSobelX;
  o.confidence.cost_threshold_check = true;
  setRawMatching(&o);
  EXPECT_EQ(o.matcher.prefilter, Prefilter::kNone);
  EXPECT_EQ(o.matcher.subpixel, Subpixel::kOff);
  EXPECT_FALSE(o.confidence.left_right_check);
  EXPECT_FALSE(o.confidence.uniqueness_check);
  EXPECT_FALSE(o.confidence.cost_threshold_check);
  EXPECT_EQ(o.matcher.window_size, StereoOptions().matcher.window_size);
}

}  // namespace
}  // namespace tools
}  // namespace embedded_stereo
