// MatchingEvidence <-> embedded_stereo/Matching: bit-exact round trip (without a master),
// zero-copy views, and every malformed message refused with the reason.
#include <gtest/gtest.h>

#include "camera_info_fixtures.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/ros/matching_conversion.h"
#include "../support/test_data.h"

namespace embedded_stereo {
namespace {

bool samePlane(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty()) return a.empty() && b.empty();
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

// Evidence of a real matching pass on a random pair (odd width: no padding assumptions).
MatchingEvidence realEvidence(bool optional_planes) {
  const cv::Mat left = testing_support::randomImage(21, 37, CV_8UC1, 3, 5);  // step != width
  const cv::Mat right = testing_support::randomImage(21, 37, CV_8UC1, 4);
  CpuBackend backend;
  MatcherOptions options;
  options.window_size = 5;
  options.min_disparity = -2;
  options.disparity_range = 9;
  EvidenceRequest request;
  request.small_window = optional_planes;
  request.texture = optional_planes;
  EXPECT_TRUE(backend.configure(options, request).ok());
  MatchingEvidence evidence;
  EXPECT_TRUE(backend.compute(left, right, &evidence).ok());
  return evidence;
}

void expectRoundTrip(const MatchingEvidence& evidence) {
  auto pair = test_fixtures::stereoPair(37, 21, 300, 300, 18, 17, 10, 0.1);
  std_msgs::Header header;
  header.frame_id = "left_optical";
  header.stamp = ros::Time(12, 34);
  Matching message;
  toMatchingMessage(evidence, header, pair.left, pair.right, 2.5f, &message);
  EXPECT_EQ(message.header.stamp, ros::Time(12, 34));
  EXPECT_EQ(message.disparity.encoding, "16SC1");
  EXPECT_EQ(message.best_cost.encoding, "32SC1");
  EXPECT_EQ(message.subpixel_scale, kSubpixelScale);
  EXPECT_EQ(message.left_info.P[2], 18.0);
  EXPECT_EQ(message.right_info.P[2], 17.0);
  EXPECT_FLOAT_EQ(message.compute_time_ms, 2.5f);

  MatchingEvidence back;
  ASSERT_TRUE(viewMatchingMessage(message, &back).ok());
  EXPECT_TRUE(samePlane(back.disparity, evidence.disparity));
  EXPECT_TRUE(samePlane(back.best_disparity, evidence.best_disparity));
  EXPECT_TRUE(samePlane(back.best_cost, evidence.best_cost));
  EXPECT_TRUE(samePlane(back.second_disparity, evidence.second_disparity));
  EXPECT_TRUE(samePlane(back.second_cost, evidence.second_cost));
  EXPECT_TRUE(samePlane(back.right_disparity, evidence.right_disparity));
  EXPECT_TRUE(samePlane(back.small_window_disparity, evidence.small_window_disparity));
  EXPECT_TRUE(samePlane(back.texture, evidence.texture));
  EXPECT_EQ(back.min_disparity, evidence.min_disparity);
  EXPECT_EQ(back.disparity_range, evidence.disparity_range);
  EXPECT_EQ(back.window_size, evidence.window_size);
  EXPECT_EQ(back.subpixel, evidence.subpixel);
  EXPECT_EQ(back.backend, evidence.backend);
  // Zero copy: the evidence points into the message.
  EXPECT_EQ(back.best_cost.data, message.best_cost.data.data());
}

TEST(MatchingConversion, RoundTripIsBitExact) { expectRoundTrip(realEvidence(false)); }

TEST(MatchingConversion, RoundTripWithOptionalPlanes) {
  const MatchingEvidence evidence = realEvidence(true);
  ASSERT_FALSE(evidence.texture.empty());
  ASSERT_FALSE(evidence.small_window_disparity.empty());
  expectRoundTrip(evidence);
}

// A backend computing into the message's planes (matchIntoMessage): the planes are the
// message's own buffers, nothing is copied, and the message equals the one the copying path
// makes, optional planes included; a plane the backend made anew is still copied in.
TEST(MatchingConversion, MatchingIntoTheMessageGivesTheSameMessage) {
  for (const bool optional : {false, true}) {
    const cv::Mat left = testing_support::randomImage(21, 37, CV_8UC1, 3);
    const cv::Mat right = testing_support::randomImage(21, 37, CV_8UC1, 4);
    CpuBackend backend;
    MatcherOptions options;
    options.window_size = 5;
    options.disparity_range = 9;
    EvidenceRequest request;
    request.small_window = request.texture = optional;
    ASSERT_TRUE(backend.configure(options, request).ok());
    auto pair = test_fixtures::stereoPair(37, 21, 300, 300, 18, 17, 10, 0.1);
    std_msgs::Header header;
    header.stamp = ros::Time(3, 4);

    MatchingEvidence copied_evidence;
    ASSERT_TRUE(backend.compute(left, right, &copied_evidence).ok());
    Matching copied;
    toMatchingMessage(copied_evidence, header, pair.left, pair.right, 1.0f, &copied);

    Matching direct;
    MatchingEvidence evidence;
    matchIntoMessage(21, 37, request, &direct, &evidence);
    const uint8_t* best_cost_buffer = direct.best_cost.data.data();
    ASSERT_TRUE(backend.compute(left, right, &evidence).ok());
    EXPECT_EQ(evidence.best_cost.data, best_cost_buffer) << "the backend did not compute into the message";
    if (optional) EXPECT_EQ(evidence.texture.data, direct.texture.data.data());
    toMatchingMessage(evidence, header, pair.left, pair.right, 1.0f, &direct);
    EXPECT_EQ(direct.best_cost.data.data(), best_cost_buffer);
    EXPECT_TRUE(direct == copied) << "optional planes " << optional;

    // A plane replaced by one of the backend's own buffers is copied into the message.
    evidence.second_cost = copied_evidence.second_cost.clone();
    evidence.second_cost.at<int32_t>(5, 7) += 1;
    toMatchingMessage(evidence, header, pair.left, pair.right, 1.0f, &direct);
    MatchingEvidence back;
    ASSERT_TRUE(viewMatchingMessage(direct, &back).ok());
    EXPECT_TRUE(samePlane(back.second_cost, evidence.second_cost));
  }
}

TEST(MatchingConversion, MissingOptionalPlanesAreEmptyImages) {
  Matching message;
  toMatchingMessage(realEvidence(false), {}, {}, {}, 0.0f, &message);
  EXPECT_EQ(message.texture.width, 0u);
  EXPECT_EQ(message.small_window_disparity.height, 0u);
  EXPECT_TRUE(message.texture.data.empty());
}

class MalformedMatching : public ::testing::Test {
 protected:
  void SetUp() override { toMatchingMessage(realEvidence(false), {}, {}, {}, 0.0f, &message_); }
  void expectRefused(const std::string& words) {
    MatchingEvidence evidence;
    const Status status = viewMatchingMessage(message_, &evidence);
    ASSERT_FALSE(status.ok()) << "expected: " << words;
    EXPECT_NE(status.message().find(words), std::string::npos) << status.message();
    EXPECT_TRUE(evidence.disparity.empty());  // left unchanged
  }
  Matching message_;
};

TEST_F(MalformedMatching, WrongEncoding) {
  message_.best_cost.encoding = "16SC1";
  expectRefused("matching.best_cost has encoding '16SC1', expected '32SC1'");
}

TEST_F(MalformedMatching, PlaneOfAnotherSize) {
  message_.second_cost.height -= 1;
  expectRefused("matching.second_cost is 37x20 but matching.disparity is 37x21");
}

TEST_F(MalformedMatching, TruncatedData) {
  message_.right_disparity.data.resize(10);
  expectRefused("matching.right_disparity has 10 bytes");
}

TEST_F(MalformedMatching, MissingMandatoryPlane) {
  message_.best_disparity = sensor_msgs::Image();
  expectRefused("matching.best_disparity");
}

TEST_F(MalformedMatching, OtherSubpixelScale) {
  message_.subpixel_scale = 256;
  expectRefused("subpixel_scale 256");
}

TEST_F(MalformedMatching, EvenWindow) {
  message_.window_size = 4;
  expectRefused("window_size 4");
}

}  // namespace
}  // namespace embedded_stereo
