// AffineCorrection: the matrices against the defining formula, the plausibility checks, and the
// YAML file (round trip, shipped identity file, refusals naming the key).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "embedded_stereo/core/rectification/affine_correction.h"
#include "../../support/test_data.h"

namespace embedded_stereo {
namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Point2d apply(const cv::Matx23d& m, const cv::Point2d& p) {
  return {m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2), m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2)};
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/affine_correction_test_" + name;
}

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AffineCorrectionTest, CentreDefaultsToTheImageCentre) {
  AffineCorrection c;
  EXPECT_EQ(affineCentre(c, cv::Size(641, 480)), cv::Point2d(320.0, 239.5));
  c.centre_x = 10.0;
  c.centre_y = 0.0;  // 0 is a given centre, not the default
  EXPECT_EQ(affineCentre(c, cv::Size(641, 480)), cv::Point2d(10.0, 0.0));
}

TEST(AffineCorrectionTest, ForwardMatrixFollowsTheDefinition) {
  AffineCorrection c;
  c.roll_degrees = 10.0;
  c.scale = 1.05;
  c.tx = -2.5;
  c.ty = 3.25;
  const cv::Size size(640, 480);
  const cv::Matx23d m = affineForwardMatrix(c, size);
  const cv::Point2d centre(319.5, 239.5);
  // The centre moves by (tx, ty) only.
  const cv::Point2d moved = apply(m, centre);
  EXPECT_NEAR(moved.x, centre.x + c.tx, 1e-9);
  EXPECT_NEAR(moved.y, centre.y + c.ty, 1e-9);
  // A point to the right of the centre turns towards +y (clockwise on screen) and scales.
  const cv::Point2d p = apply(m, centre + cv::Point2d(100.0, 0.0));
  const double angle = 10.0 * kPi / 180.0;
  EXPECT_NEAR(p.x, centre.x + 105.0 * std::cos(angle) + c.tx, 1e-9);
  EXPECT_NEAR(p.y, centre.y + 105.0 * std::sin(angle) + c.ty, 1e-9);
  EXPECT_GT(p.y, moved.y);
  // Below the centre turns towards -x.
  const cv::Point2d q = apply(m, centre + cv::Point2d(0.0, 100.0));
  EXPECT_NEAR(q.x, centre.x - 105.0 * std::sin(angle) + c.tx, 1e-9);
  EXPECT_NEAR(q.y, centre.y + 105.0 * std::cos(angle) + c.ty, 1e-9);
}

TEST(AffineCorrectionTest, InverseUndoesForward) {
  AffineCorrection c;
  c.roll_degrees = -7.3;
  c.scale = 0.93;
  c.tx = 11.0;
  c.ty = -4.5;
  c.centre_x = 100.0;
  c.centre_y = 50.0;
  const cv::Size size(320, 240);
  const cv::Matx23d f = affineForwardMatrix(c, size), g = affineInverseMatrix(c, size);
  for (const cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(319, 0), cv::Point2d(17.25, 200.5)}) {
    const cv::Point2d back = apply(g, apply(f, p));
    EXPECT_NEAR(back.x, p.x, 1e-9);
    EXPECT_NEAR(back.y, p.y, 1e-9);
  }
}

TEST(AffineCorrectionTest, ChecksRefuseImplausibleCorrections) {
  const cv::Size size(640, 480);
  EXPECT_TRUE(checkAffineCorrection(AffineCorrection{}, size).ok());
  EXPECT_TRUE(checkAffineCorrection(AffineCorrection{}, cv::Size()).ok());
  struct Case {
    const char* what;
    void (*set)(AffineCorrection*);
    const char* expected;  // in the message
  };
  const Case cases[] = {
      {"roll", [](AffineCorrection* c) { c->roll_degrees = 15.5; }, "roll_degrees"},
      {"nan roll", [](AffineCorrection* c) { c->roll_degrees = std::nan(""); }, "roll_degrees"},
      {"scale low", [](AffineCorrection* c) { c->scale = 0.7; }, "scale"},
      {"scale high", [](AffineCorrection* c) { c->scale = 1.3; }, "scale"},
      {"inf tx", [](AffineCorrection* c) { c->tx = INFINITY; }, "tx"},
      {"tx", [](AffineCorrection* c) { c->tx = 161.0; }, "tx"},
      {"ty", [](AffineCorrection* c) { c->ty = -121.0; }, "ty"},
      {"centre_x", [](AffineCorrection* c) { c->centre_x = 640.0; }, "centre_x"},
      {"centre_y", [](AffineCorrection* c) { c->centre_y = 479.5; }, "centre_y"},
  };
  for (const Case& k : cases) {
    AffineCorrection c;
    k.set(&c);
    const Status s = checkAffineCorrection(c, size);
    EXPECT_FALSE(s.ok()) << k.what;
    EXPECT_NE(s.message().find(k.expected), std::string::npos) << k.what << ": " << s.message();
  }
  AffineCorrection limits;
  limits.roll_degrees = -15.0;
  limits.scale = 1.25;
  limits.tx = 160.0;
  limits.ty = -120.0;
  limits.centre_x = 639.0;
  limits.centre_y = 0.0;
  EXPECT_TRUE(checkAffineCorrection(limits, size).ok());
  AffineCorrection shifted;
  shifted.tx = 161.0;  // only a size makes tx implausible
  EXPECT_TRUE(checkAffineCorrection(shifted, cv::Size()).ok());
}

TEST(AffineCorrectionTest, WriteThenReadGivesTheSameNumbersAndKeepsTheComment) {
  AffineCorrection c;
  c.roll_degrees = 1.2345678901234567;
  c.tx = -2.7;
  c.ty = 0.1 + 0.2;  // not a short decimal
  c.scale = 1.01;
  c.centre_x = 320.25;
  c.centre_y = -1.0;
  const std::string path = tempPath("roundtrip.yaml");
  const Status written = writeAffineCorrection(path, c, "estimate: line one\n\nline three");
  ASSERT_TRUE(written.ok()) << written.message();
  const std::string text = readText(path);
  EXPECT_EQ(text.rfind("# estimate: line one\n#\n# line three\n", 0), 0u) << text;
  AffineCorrection back;
  const Status read = readAffineCorrection(path, &back);
  ASSERT_TRUE(read.ok()) << read.message();
  EXPECT_EQ(back.roll_degrees, c.roll_degrees);
  EXPECT_EQ(back.tx, c.tx);
  EXPECT_EQ(back.ty, c.ty);
  EXPECT_EQ(back.scale, c.scale);
  EXPECT_EQ(back.centre_x, c.centre_x);
  EXPECT_EQ(back.centre_y, c.centre_y);
  std::remove(path.c_str());
}

TEST(AffineCorrectionTest, ShippedIdentityFileHoldsEveryKeyAtItsDefault) {
  const std::string path = testing_support::sourceDir() + "/config/affine_identity.yaml";
  AffineCorrection c;
  c.roll_degrees = 3.0;  // must be overwritten
  const Status read = readAffineCorrection(path, &c);
  ASSERT_TRUE(read.ok()) << read.message();
  const AffineCorrection d;
  EXPECT_EQ(c.roll_degrees, d.roll_degrees);
  EXPECT_EQ(c.tx, d.tx);
  EXPECT_EQ(c.ty, d.ty);
  EXPECT_EQ(c.scale, d.scale);
  EXPECT_EQ(c.centre_x, d.centre_x);
  EXPECT_EQ(c.centre_y, d.centre_y);
  const std::string text = readText(path);
  for (const char* key : {"roll_degrees:", "tx:", "ty:", "scale:", "centre_x:", "centre_y:"}) {
    EXPECT_NE(text.find(std::string("\n") + key), std::string::npos) << key;
  }
}

TEST(AffineCorrectionTest, MissingKeysKeepTheirDefaults) {
  AffineCorrection c;
  const Status s = parseAffineCorrection("roll_degrees: 0.5\nty: -1e-1\n", &c);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(c.roll_degrees, 0.5);
  EXPECT_EQ(c.ty, -0.1);
  EXPECT_EQ(c.tx, 0.0);
  EXPECT_EQ(c.scale, 1.0);
  EXPECT_EQ(c.centre_x, -1.0);
}

TEST(AffineCorrectionTest, ParseRefusesBadDocumentsNamingTheProblem) {
  const struct {
    const char* yaml;
    const char* expected;
  } cases[] = {
      {"roll_degrees: 1\nshift: 2\n", "shift"},
      {"tx: abc\n", "tx"},
      {"ty: .inf\n", "ty"},
      {"scale: .nan\n", "scale"},
      {"tx: [1, 2]\n", "tx"},
      {"tx: 1.5px\n", "tx"},
      {"tx: true\n", "tx"},
      {"tx:\n", "tx"},
      {"tx: 1\ntx: 2\n", "twice"},
      {"roll_degrees: 20\n", "roll_degrees"},
      {"scale: 2\n", "scale"},
      {"- 1\n- 2\n", "mapping"},
      {"", "empty"},
      {"tx: [1, 2\n", "YAML"},
      {"tx: 1\n---\ntx: 2\n", "more than one YAML document"},
      {"tx: 1\n...\nty: 2\n", "more than one YAML document"},
  };
  for (const auto& k : cases) {
    AffineCorrection c;
    c.tx = 7.0;
    const Status s = parseAffineCorrection(k.yaml, &c);
    EXPECT_FALSE(s.ok()) << k.yaml;
    EXPECT_NE(s.message().find(k.expected), std::string::npos) << k.yaml << " -> " << s.message();
    EXPECT_EQ(c.tx, 7.0) << "a refused document must leave the output alone: " << k.yaml;
  }
  EXPECT_FALSE(parseAffineCorrection("tx: 1\n", nullptr).ok());
}

TEST(AffineCorrectionTest, DocumentMarkersAroundOneDocumentAreFine) {
  AffineCorrection c;
  const Status s = parseAffineCorrection("# comment\n---\ntx: 1.5\n...\n# end\n", &c);
  ASSERT_TRUE(s.ok()) << s.message();
  EXPECT_EQ(c.tx, 1.5);
}

// Mutated files (bytes replaced, inserted, cut) are read or refused, never crash or hang.
TEST(AffineCorrectionTest, MutatedFilesAreReadOrRefused) {
  const std::string valid = "roll_degrees: 1.25\ntx: -2.5\nty: 3\nscale: 1.01\ncentre_x: -1\ncentre_y: 20\n";
  const std::string alphabet = "-:.#\n []{}'\"0123456789e,&*!|>%@`tx";
  cv::RNG rng(42);
  int refused = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = valid;
    const int edits = 1 + rng.uniform(0, 4);
    for (int e = 0; e < edits && !text.empty(); ++e) {
      const size_t at = static_cast<size_t>(rng.uniform(0, static_cast<int>(text.size())));
      const char c = alphabet[rng.uniform(0, static_cast<int>(alphabet.size()))];
      switch (rng.uniform(0, 3)) {
        case 0: text[at] = c; break;
        case 1: text.insert(at, 1, c); break;
        default: text.erase(at, 1 + rng.uniform(0, 8)); break;
      }
    }
    AffineCorrection parsed;
    const Status s = parseAffineCorrection(text, &parsed);
    if (s.ok()) {
      EXPECT_TRUE(checkAffineCorrection(parsed, cv::Size()).ok()) << text;
    } else {
      ++refused;
      EXPECT_FALSE(s.message().empty());
    }
  }
  EXPECT_GT(refused, 100);
}

TEST(AffineCorrectionTest, ReadAndWriteRefuseUnusablePaths) {
  AffineCorrection c;
  const Status missing = readAffineCorrection("/nonexistent/affine.yaml", &c);
  EXPECT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("/nonexistent/affine.yaml"), std::string::npos);
  const Status directory = readAffineCorrection(::testing::TempDir(), &c);
  EXPECT_FALSE(directory.ok());
  EXPECT_NE(directory.message().find("is a directory"), std::string::npos) << directory.message();
  const Status bad_key_file = [&] {
    const std::string path = tempPath("bad.yaml");
    std::ofstream(path) << "roll: 1\n";
    const Status s = readAffineCorrection(path, &c);
    std::remove(path.c_str());
    return s;
  }();
  EXPECT_FALSE(bad_key_file.ok());
  EXPECT_NE(bad_key_file.message().find("bad.yaml"), std::string::npos) << bad_key_file.message();
  EXPECT_NE(bad_key_file.message().find("'roll'"), std::string::npos) << bad_key_file.message();
  EXPECT_FALSE(writeAffineCorrection("/nonexistent/dir/affine.yaml", c).ok());
  AffineCorrection nan;
  nan.ty = std::nan("");
  EXPECT_FALSE(writeAffineCorrection(tempPath("nan.yaml"), nan).ok());
}

}  // namespace
}  // namespace embedded_stereo
