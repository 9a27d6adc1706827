// CpuBackend across frames: its buffers are reused between frames and must never alias the
// caller's images (issue 7, fault 1: `prefilter` switched at run time).
#include <gtest/gtest.h>

#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/core/cost_volume_matcher.h"
#include "../support/evidence_checks.h"
#include "../support/test_data.h"

namespace embedded_stereo {
namespace {

// Shifted random texture: a pair the matcher finds disparities in.
void makePair(unsigned seed, cv::Mat* left, cv::Mat* right) {
  *left = testing_support::randomImage(48, 80, CV_8UC1, seed);
  *right = cv::Mat(left->size(), CV_8UC1, cv::Scalar(0));
  (*left)(cv::Rect(5, 0, left->cols - 5, left->rows)).copyTo((*right)(cv::Rect(0, 0, left->cols - 5, left->rows)));
}

MatcherOptions options(Prefilter prefilter) {
  MatcherOptions o;
  o.window_size = 7;
  o.disparity_range = 16;
  o.prefilter = prefilter;
  return o;
}

using testing_support::expectSameEvidence;

// Frame 1 without prefilter on images the caller owns (headers on its memory, like a ROS
// message's buffer), then frame 2 with each prefilter: frame 1's images stay untouched and
// frame 2's evidence equals that of a backend that never saw frame 1.
TEST(CpuBackend, SwitchingThePrefilterNeverWritesIntoAnEarlierInput) {
  cv::Mat left1, right1, left2, right2;
  makePair(1, &left1, &right1);
  makePair(2, &left2, &right2);
  const cv::Mat left1_copy = left1.clone(), right1_copy = right1.clone();
  const cv::Mat left1_view(left1.rows, left1.cols, CV_8UC1, left1.data, left1.step);
  const cv::Mat right1_view(right1.rows, right1.cols, CV_8UC1, right1.data, right1.step);
  for (Prefilter p : {Prefilter::kSobelX, Prefilter::kGaussian, Prefilter::kLoG}) {
    CpuBackend backend;
    MatchingEvidence evidence;
    ASSERT_TRUE(backend.configure(options(Prefilter::kNone)).ok());
    ASSERT_TRUE(backend.compute(left1_view, right1_view, &evidence).ok());
    ASSERT_TRUE(backend.configure(options(p)).ok());
    ASSERT_TRUE(backend.compute(left2, right2, &evidence).ok());
    EXPECT_EQ(cv::norm(left1, left1_copy, cv::NORM_INF), 0) << toString(p) << ": left input written";
    EXPECT_EQ(cv::norm(right1, right1_copy, cv::NORM_INF), 0) << toString(p) << ": right input written";

    CpuBackend fresh;
    MatchingEvidence expected;
    ASSERT_TRUE(fresh.configure(options(p)).ok());
    ASSERT_TRUE(fresh.compute(left2, right2, &expected).ok());
    expectSameEvidence(evidence, expected, toString(p));
    // And back: no prefilter again gives what a fresh backend gives.
    ASSERT_TRUE(backend.configure(options(Prefilter::kNone)).ok());
    ASSERT_TRUE(backend.compute(left1_view, right1_view, &evidence).ok());
    ASSERT_TRUE(fresh.configure(options(Prefilter::kNone)).ok());
    ASSERT_TRUE(fresh.compute(left1, right1, &expected).ok());
    expectSameEvidence(evidence, expected, std::string(toString(p)) + " then none");
  }
}

// Census and semi-global options run the cost-volume matcher: the backend's evidence is the
// reference's, texture comes from the unfiltered image, and the multi-window check (which needs
// the SAD block matcher's small window) is refused with the reason.
TEST(CpuBackend, CensusAndSemiGlobalOptionsRunTheCostVolumeMatcher) {
  cv::Mat left, right;
  makePair(7, &left, &right);
  MatcherOptions o = options(Prefilter::kSobelX);
  o.cost = MatchingCost::kCensusSad;
  o.aggregation = Aggregation::kSgm8;
  o.window_size = 3;
  o.census_width = 5, o.census_height = 5;
  o.prefilter_cap = 15;
  CpuBackend backend;
  EvidenceRequest request;
  request.texture = true;
  ASSERT_TRUE(backend.configure(o, request).ok());
  MatchingEvidence got, ref;
  ASSERT_TRUE(backend.compute(left, right, &got).ok());
  ASSERT_TRUE(computeReferenceCostVolumeEvidence(left, right, o, &ref).ok());
  expectSameEvidence(got, ref, "census_sad sgm8");
  cv::Mat texture;
  computeWindowVariance(left, o.window_size, &texture);
  ASSERT_FALSE(got.texture.empty());
  cv::Mat got_texture = got.texture.clone();
  cv::patchNaNs(got_texture, -1);  // NaN where the window leaves the image, in both
  cv::patchNaNs(texture, -1);
  EXPECT_EQ(cv::norm(got_texture, texture, cv::NORM_INF), 0);
  // The next frame refills the same texture plane in place (no allocation per frame; the
  // header held here keeps the old buffer alive, so a new one could not get its address).
  const cv::Mat previous_texture = got.texture;
  cv::Mat left2, right2;
  makePair(8, &left2, &right2);
  ASSERT_TRUE(backend.compute(left2, right2, &got).ok());
  EXPECT_EQ(got.texture.data, previous_texture.data);
  computeWindowVariance(left2, o.window_size, &texture);
  got_texture = got.texture.clone();
  cv::patchNaNs(got_texture, -1);
  cv::patchNaNs(texture, -1);
  EXPECT_EQ(cv::norm(got_texture, texture, cv::NORM_INF), 0);

  request = EvidenceRequest();
  request.small_window = true;
  const Status s = backend.configure(o, request);
  EXPECT_NE(s.message().find("needs the SAD block matcher"), std::string::npos) << s.message();
  EXPECT_EQ(backend.options().aggregation, Aggregation::kSgm8) << "the previous configuration stays";
  o.window_size = 1;
  o.cost = MatchingCost::kCensus;
  EXPECT_TRUE(backend.configure(o).ok()) << "window 1 with a census cost";
  request = EvidenceRequest();
  request.texture = true;
  const Status t = backend.configure(o, request);
  EXPECT_NE(t.message().find("texture check needs window_size >= 3"), std::string::npos)
      << t.message();
  EXPECT_FALSE(backend.request().texture) << "the previous configuration stays";
}

// A backend that states only its name (as a plugin written before census costs and
// semi-global aggregation would) is taken to do the thesis's SAD over the window: it refuses
// the others instead of being handed options it would ignore.
TEST(StereoBackend, CapabilitiesDefaultToSadOverTheWindow) {
  struct NamedOnly : StereoBackend {
    BackendCapabilities capabilities() const override {
      BackendCapabilities c;
      c.name = "named_only";
      return c;
    }
    Status compute(const cv::Mat&, const cv::Mat&, MatchingEvidence*) override { return Status::Ok(); }
    Status onConfigure(const MatcherOptions&, const EvidenceRequest&) override { return Status::Ok(); }
  } backend;
  MatcherOptions o = options(Prefilter::kSobelX);
  EXPECT_TRUE(backend.configure(o).ok());
  o.cost = MatchingCost::kCensus;
  Status s = backend.configure(o);
  EXPECT_NE(s.message().find("has no matching cost 'census'"), std::string::npos) << s.message();
  o.cost = MatchingCost::kSad;
  o.aggregation = Aggregation::kSgm4;
  s = backend.configure(o);
  EXPECT_NE(s.message().find("has no aggregation 'sgm4'"), std::string::npos) << s.message();
  CpuBackend cpu;
  EXPECT_TRUE(cpu.configure(o).ok()) << "the CPU backend does every cost and aggregation";
}

// The optional planes the options can give are the ones configure() accepts: both with the SAD
// block matcher at window 5 or more, texture only at window 3, neither for census at window 1.
TEST(StereoBackend, PossibleEvidenceIsWhatConfigureAccepts) {
  CpuBackend backend;
  MatcherOptions sad = options(Prefilter::kSobelX);
  MatcherOptions sad3 = sad;
  sad3.window_size = 3;
  MatcherOptions census = sad;
  census.cost = MatchingCost::kCensus;
  census.aggregation = Aggregation::kSgm8;
  census.window_size = 1;
  for (const MatcherOptions& o : {sad, sad3, census}) {
    const EvidenceRequest possible = possibleEvidence(o);
    EXPECT_TRUE(backend.configure(o, possible).ok()) << o.window_size;
    EvidenceRequest all;
    all.small_window = all.texture = true;
    EXPECT_EQ(backend.configure(o, all).ok(), possible.small_window && possible.texture) << o.window_size;
  }
  EXPECT_TRUE(possibleEvidence(sad).small_window && possibleEvidence(sad).texture);
  EXPECT_TRUE(!possibleEvidence(sad3).small_window && possibleEvidence(sad3).texture);
  EXPECT_TRUE(!possibleEvidence(census).small_window && !possibleEvidence(census).texture);
}

}  // namespace
}  // namespace embedded_stereo
