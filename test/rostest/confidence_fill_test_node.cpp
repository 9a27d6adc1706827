// rostest node of confidence_fill.test: one pipeline (launch/playback.launch on the synthetic
// bag) and one extra confidence_filter nodelet per fill mode, in <fill_namespace>/<mode>, all
// fed by the pipeline's matching topic. It waits until every filter and the pipeline are
// connected, resumes the paused player, records each filter's disparity, confidence and
// statistics (and the pipeline's own disparity) by frame, and checks per mode: the confidence
// is consistent with the disparity and the statistics, invalidate fills nothing and equals the
// pipeline's output, filling never changes a measured pixel, the filled pixels follow the
// mode's rule (fill_output_checks.h) and are plausible against the ground truth, and every
// nodelet is still alive.
//
// Private parameters: scenario, bag (deleted at the end), player_service, rate_hz, lead_good,
// bad_rounds, tail_good (the sequence, as given to make_synthetic_bag_node), pipeline_namespace,
// fill_namespace, modes (must include invalidate, the reference), fill_window_size (as given to
// the weighted filter), min_frames (good frames each mode must deliver complete), max_frames
// (frames checked per mode), min_filled_within_one_pixel (dict mode -> fraction), and
// required_nodes.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>

#include "../support/synthetic_scene.h"
#include "../support/synthetic_sequence.h"
#include "fill_output_checks.h"
#include "fill_output_recorder.h"
#include "pipeline_output_recorder.h"
#include "synthetic_output_checks.h"

namespace embedded_stereo {
namespace testing_support {
namespace {

const char* const kLeftFrame = "synthetic_left_optical";
const char* const kReferenceMode = "invalidate";

struct TestSetup {
  std::string scenario, pipeline_ns, fill_ns, player_service, bag;
  std::vector<std::string> modes, required_nodes;
  std::map<std::string, double> min_within_one;
  int fill_window_size = 7, min_frames = 3, max_frames = 4;
  SyntheticRig rig;
  SyntheticSceneGeometry geometry;
  SyntheticSequence sequence;
  SyntheticStereoPair truth;
  std::unique_ptr<FillOutputRecorder> recorder;
  bool connected = false, player_resumed = false;
};

class ConfidenceFillTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_ = new TestSetup;
    TestSetup& s = *s_;
    ros::NodeHandle nh, pnh("~");
    pnh.param<std::string>("scenario", s.scenario, "parallel");
    pnh.param<std::string>("pipeline_namespace", s.pipeline_ns, "/stereo");
    pnh.param<std::string>("fill_namespace", s.fill_ns, "/fill");
    pnh.param<std::string>("player_service", s.player_service, "");
    pnh.param<std::string>("bag", s.bag, "");
    pnh.param("modes", s.modes, std::vector<std::string>());
    pnh.param("required_nodes", s.required_nodes, std::vector<std::string>());
    pnh.param("min_filled_within_one_pixel", s.min_within_one, s.min_within_one);
    pnh.param("fill_window_size", s.fill_window_size, s.fill_window_size);
    pnh.param("min_frames", s.min_frames, s.min_frames);
    pnh.param("max_frames", s.max_frames, s.max_frames);
    s.max_frames = std::max(1, s.max_frames);
    int lead = 4, rounds = 1, tail = 4;
    double rate = 5.0;
    pnh.param("lead_good", lead, lead);
    pnh.param("bad_rounds", rounds, rounds);
    pnh.param("tail_good", tail, tail);
    pnh.param("rate_hz", rate, rate);
    if (!syntheticScenario(s.scenario, &s.rig, &s.geometry)) return;
    s.sequence = makeSyntheticSequence(lead, rounds, tail, rate);
    s.truth = renderSyntheticScene(s.rig, s.geometry);

    s.recorder.reset(new FillOutputRecorder(nh, s.sequence, s.pipeline_ns, s.fill_ns, s.modes));
    ros::AsyncSpinner spinner(2);
    spinner.start();
    const ros::WallTime connect_deadline = ros::WallTime::now() + ros::WallDuration(60.0);
    while (ros::ok() && !s.recorder->connected() && ros::WallTime::now() < connect_deadline)
      ros::WallDuration(0.1).sleep();
    s.connected = s.recorder->connected();
    ros::WallDuration(1.0).sleep();  // let the remaining connections of the chain settle
    s.player_resumed = s.player_service.empty() ||
                       PipelineOutputRecorder::resumePlayer(s.player_service, 20.0);
    // Done when every topic has the sequence's last frame, or at the deadline.
    const double duration = s.sequence.frames.size() / rate;
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(duration + 20.0);
    while (ros::ok() && !s.recorder->complete() && ros::WallTime::now() < deadline)
      ros::WallDuration(0.1).sleep();
    ros::WallDuration(0.5).sleep();  // late frames
    s.recorder->shutdown();
    spinner.stop();
  }

  static void TearDownTestSuite() {
    if (!s_->bag.empty()) std::remove(s_->bag.c_str());
    delete s_;
  }

  void SetUp() override {
    ASSERT_FALSE(s_->sequence.frames.empty()) << "unknown ~scenario '" << s_->scenario << "'";
    ASSERT_TRUE(filters().count(kReferenceMode))
        << "~modes must include " << kReferenceMode;
    ASSERT_TRUE(s_->connected) << "within 60 s, some " << s_->fill_ns << "/<mode>/{disparity,"
                               << "confidence,statistics} got no publisher, or the pipeline's "
                               << "raw images no subscriber";
    ASSERT_TRUE(s_->player_resumed) << "the player's " << s_->player_service << " never appeared";
  }

  // One frame of one filter with the invalidate output of the same frame.
  struct Frame {
    int index;
    cv::Mat disparity, confidence, ref_disparity, ref_confidence;
    const stereo_msgs::DisparityImage* disparity_msg;
    const FrameStatistics* statistics;
  };

  // The good frames (at most max_frames, the last one included) that the filter and the
  // invalidate filter both delivered complete.
  static std::vector<Frame> framesOf(const FilterRecord& f) {
    const FilterRecord& ref = filters().at(kReferenceMode);
    std::vector<int> indices;
    for (const auto& kv : f.disparity.by_frame) {
      const int i = kv.first;
      if (s_->sequence.frames[i] == SyntheticFrameKind::kGood && f.confidence.by_frame.count(i) &&
          f.statistics.by_frame.count(i) && ref.disparity.by_frame.count(i) &&
          ref.confidence.by_frame.count(i))
        indices.push_back(i);
    }
    if (static_cast<int>(indices.size()) > s_->max_frames)
      indices.erase(indices.begin() + (s_->max_frames - 1), indices.end() - 1);
    std::vector<Frame> frames;
    const cv::Size size = s_->truth.depth.size();
    for (int i : indices) {
      Frame fr{i, {}, {}, {}, {}, f.disparity.by_frame.at(i).get(),
               f.statistics.by_frame.at(i).get()};
      std::string problem;
      fr.disparity = viewFloatImage(fr.disparity_msg->image, size, "disparity", &problem);
      fr.confidence = viewFloatImage(*f.confidence.by_frame.at(i), size, "confidence", &problem);
      fr.ref_disparity = viewFloatImage(ref.disparity.by_frame.at(i)->image, size,
                                        "invalidate disparity", &problem);
      fr.ref_confidence =
          viewFloatImage(*ref.confidence.by_frame.at(i), size, "invalidate confidence", &problem);
      EXPECT_EQ(problem, "") << f.mode << " frame " << i;
      if (problem.empty()) frames.push_back(fr);
    }
    return frames;
  }

  static std::map<std::string, FilterRecord>& filters() { return s_->recorder->filters; }

  static TestSetup* s_;
};

TestSetup* ConfidenceFillTest::s_ = nullptr;

TEST_F(ConfidenceFillTest, EveryFilterPublishesItsGoodFramesAndGoesOnAfterTheBadOnes) {
  const int last_bad = s_->sequence.lastBadFrame();
  for (const auto& kv : filters()) {
    const FilterRecord& f = kv.second;
    SCOPED_TRACE("fill " + f.mode);
    ASSERT_TRUE(f.known_mode) << "~modes: unknown fill '" << f.mode << "'";
    EXPECT_GE(static_cast<int>(framesOf(f).size()), std::min(s_->min_frames, s_->max_frames))
        << "good frames with disparity, confidence, statistics and the invalidate output";
    std::printf("[fill %s] good frames received: disparity %zu, confidence %zu, statistics %zu "
                "of %d\n", f.mode.c_str(), f.disparity.by_frame.size(),
                f.confidence.by_frame.size(), f.statistics.by_frame.size(),
                s_->sequence.goodFrames());
    int after_bad = 0;
    for (const auto& d : f.disparity.by_frame) {
      EXPECT_EQ(s_->sequence.frames[d.first], SyntheticFrameKind::kGood) << "frame " << d.first;
      after_bad += d.first > last_bad;
    }
    EXPECT_GT(after_bad, 0) << "no output after the last bad frame";
    EXPECT_EQ(f.disparity.unknown_stamps + f.confidence.unknown_stamps, 0);
    EXPECT_EQ(f.disparity.duplicates + f.confidence.duplicates + f.statistics.duplicates, 0);
  }
}

TEST_F(ConfidenceFillTest, ConfidenceIsConsistentWithDisparityAndStatistics) {
  cv::Mat everywhere(s_->truth.depth.size(), CV_8U, cv::Scalar(255));
  for (const auto& kv : filters()) {
    for (const Frame& fr : framesOf(kv.second)) {
      SCOPED_TRACE("fill " + kv.first + ", frame " + std::to_string(fr.index));
      const ConfidenceFigures c = checkConfidence(fr.disparity, fr.confidence);
      EXPECT_EQ(c.out_of_range, 0) << "confidence outside [0, 1]";
      EXPECT_EQ(c.zero_mismatch, 0) << "confidence must be 0 exactly where disparity is NaN";
      EXPECT_EQ(c.odd_low_confidence, 0) << "below 1/64 only the filled value 1/128 is allowed";
      EXPECT_EQ(c.finite, c.measured + c.filled) << "a valid pixel is either measured or filled";
      EXPECT_EQ(static_cast<int>(fr.statistics->pixels), c.pixels);
      EXPECT_EQ(static_cast<int>(fr.statistics->valid), c.finite);
      EXPECT_EQ(static_cast<int>(fr.statistics->filled), c.filled)
          << "statistics.filled != pixels with confidence 1/128";
      EXPECT_EQ(
          checkDisparity(*fr.disparity_msg, s_->truth, everywhere, s_->rig, kLeftFrame).problem,
          "");
      if (HasFailure()) return;
    }
  }
}

TEST_F(ConfidenceFillTest, InvalidateFillsNothingAndEqualsThePipelineOutput) {
  const FilterRecord& ref = filters().at(kReferenceMode);
  int compared = 0;
  for (const Frame& fr : framesOf(ref)) {
    SCOPED_TRACE("frame " + std::to_string(fr.index));
    const ConfidenceFigures c = checkConfidence(fr.disparity, fr.confidence);
    EXPECT_EQ(c.filled, 0);
    EXPECT_EQ(fr.statistics->filled, 0u);
    EXPECT_GT(c.density(), 0.5) << "the scene is textured: most pixels must be measured";
    const auto pipeline = s_->recorder->pipeline_disparity.by_frame.find(fr.index);
    if (pipeline == s_->recorder->pipeline_disparity.by_frame.end()) continue;
    std::string problem;
    const cv::Mat p = viewFloatImage(pipeline->second->image, fr.disparity.size(), "", &problem);
    ASSERT_EQ(problem, "");
    int differ = 0;
    for (int y = 0; y < p.rows; ++y)
      for (int x = 0; x < p.cols; ++x)
        differ += !sameBits(p.at<float>(y, x), fr.disparity.at<float>(y, x));
    EXPECT_EQ(differ, 0) << "pixels differ from " << s_->pipeline_ns << "/disparity";
    ++compared;
    if (compared == 1)
      std::printf("[fill invalidate] density %.4f (%d of %d), filled 0\n", c.density(), c.finite,
                  c.pixels);
  }
  EXPECT_GT(compared, 0) << "no frame of " << s_->pipeline_ns << "/disparity to compare with";
}

TEST_F(ConfidenceFillTest, FillingNeverChangesAMeasuredPixelAndRaisesTheDensity) {
  for (const auto& kv : filters()) {
    if (kv.first == kReferenceMode) continue;
    for (const Frame& fr : framesOf(kv.second)) {
      SCOPED_TRACE("fill " + kv.first + ", frame " + std::to_string(fr.index));
      const MeasuredFigures m =
          compareMeasured(fr.disparity, fr.confidence, fr.ref_disparity, fr.ref_confidence);
      EXPECT_EQ(m.lost + m.gained + m.changed, 0)
          << m.lost << " lost, " << m.gained << " gained, " << m.changed << " changed of "
          << m.reference_measured << " measured pixels of the invalidate output";
      const ConfidenceFigures c = checkConfidence(fr.disparity, fr.confidence);
      const ConfidenceFigures r = checkConfidence(fr.ref_disparity, fr.ref_confidence);
      EXPECT_GT(c.filled, 0);
      if (kv.second.strategy == FillStrategy::kNearest)
        EXPECT_EQ(c.finite, c.pixels) << "nearest fills every pixel";
      else
        EXPECT_GT(c.density(), r.density());
    }
  }
}

TEST_F(ConfidenceFillTest, FilledPixelsFollowTheRuleOfTheirMode) {
  for (const auto& kv : filters()) {
    for (const Frame& fr : framesOf(kv.second)) {
      SCOPED_TRACE("fill " + kv.first + ", frame " + std::to_string(fr.index));
      const RuleFigures r = checkFillRule(kv.second.strategy, s_->fill_window_size,
                                          fr.ref_disparity, fr.disparity, fr.confidence);
      EXPECT_EQ(r.wrong_set, 0) << "of " << r.unmeasured << " unmeasured pixels; " << r.first;
      EXPECT_EQ(r.wrong_value, 0) << "of " << r.unmeasured << " unmeasured pixels; " << r.first;
      if (HasFailure()) break;
    }
  }
}

TEST_F(ConfidenceFillTest, FilledValuesArePlausibleAgainstTheGroundTruth) {
  for (const auto& kv : filters()) {
    if (kv.first == kReferenceMode) continue;
    const auto bound = s_->min_within_one.find(kv.first);
    ASSERT_NE(bound, s_->min_within_one.end())
        << "~min_filled_within_one_pixel has no bound for " << kv.first;
    bool printed = false;
    for (const Frame& fr : framesOf(kv.second)) {
      SCOPED_TRACE("fill " + kv.first + ", frame " + std::to_string(fr.index));
      const FilledTruthFigures t =
          checkFilledAgainstTruth(fr.disparity, fr.confidence, s_->truth.geometric_disparity);
      EXPECT_GE(t.withinOne(), bound->second) << "mean |error| " << t.mean_abs_error << " px";
      if (printed) continue;
      printed = true;
      const ConfidenceFigures c = checkConfidence(fr.disparity, fr.confidence);
      std::printf("[fill %s] density %.4f, filled %d, filled within 1 px %.4f (bound %.2f), "
                  "mean |error| %.3f px\n",
                  kv.first.c_str(), c.density(), c.filled, t.withinOne(), bound->second,
                  t.mean_abs_error);
    }
  }
}

// Inside the row gaps bounded on both sides (in this scene mostly the band right of the box,
// which the left-right check rejects: box on the left of the gap, plane on the right), the
// farther bound (background) is right more often than the left one (previous).
TEST_F(ConfidenceFillTest, BackgroundFillBeatsPreviousInsideBoundedRowGaps) {
  if (!filters().count("background") || !filters().count("previous"))
    GTEST_SKIP() << "needs the modes background and previous";
  const std::vector<Frame> previous = framesOf(filters().at("previous"));
  int compared = 0;
  for (const Frame& bg : framesOf(filters().at("background"))) {
    for (const Frame& pr : previous) {
      if (pr.index != bg.index) continue;
      SCOPED_TRACE("frame " + std::to_string(bg.index));
      const cv::Mat gaps = boundedRowGaps(bg.ref_disparity);
      const FilledTruthFigures b = checkFilledAgainstTruth(bg.disparity, bg.confidence,
                                                           s_->truth.geometric_disparity, gaps);
      const FilledTruthFigures p = checkFilledAgainstTruth(pr.disparity, pr.confidence,
                                                           s_->truth.geometric_disparity, gaps);
      ASSERT_GT(b.filled, 0) << "no bounded gap in the invalidate output";
      EXPECT_GT(b.within_one_pixel, p.within_one_pixel) << "of " << b.filled << " gap pixels";
      if (compared++ == 0)
        std::printf("[fill background vs previous] %d pixels in bounded row gaps: within 1 px "
                    "%.4f vs %.4f, mean |error| %.3f vs %.3f px\n",
                    b.filled, b.withinOne(), p.withinOne(), b.mean_abs_error, p.mean_abs_error);
    }
  }
  EXPECT_GT(compared, 0) << "no frame delivered by both";
}

TEST_F(ConfidenceFillTest, AllNodeletsAreStillAlive) {
  for (const std::string& node : s_->required_nodes)
    EXPECT_TRUE(PipelineOutputRecorder::nodeAnswers(node)) << node << " does not answer: died?";
}

}  // namespace
}  // namespace testing_support
}  // namespace embedded_stereo

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "confidence_fill_test");
  ros::NodeHandle nh;  // keeps the node up for the whole test run
  return RUN_ALL_TESTS();
}
