// Bit-exactness across architectures (issue 19): the same inputs give byte-identical evidence,
// filtered disparity and confidence planes on every CPU (x86-64 with the AVX2 and the baseline
// kernels, aarch64 with its own) for every shipped preset (config/*.yaml) and for the FPGA
// backend's in-process `model` device. Each output plane is digested (FNV-1a 64 over the bytes
// of each row, no padding) and compared with test/data/cross_architecture_digests.txt, which
// the x86-64 build wrote; the inputs are made with integer arithmetic only, so they are the same
// bytes everywhere.
//
// Needs no ROS (it runs under qemu-aarch64 too). Environment:
//   EMBEDDED_STEREO_WRITE_DIGESTS=PATH  writes the digests to PATH instead of comparing them
//                                       (after checking that every kernel of this CPU agrees);
//   EMBEDDED_STEREO_SOURCE_DIR=DIR      the repository (config/, test/data/) if not the one this
//                                       test was built from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "../support/preset_options.h"
#include "../support/test_data.h"
#include "embedded_stereo/backends/cpu_backend.h"
#include "embedded_stereo/backends/fpga_backend.h"
#include "embedded_stereo/core/confidence_filter.h"
#include "embedded_stereo/core/sad_matcher.h"

namespace embedded_stereo {
namespace {

using testing_support::PresetOptions;

const char* const kDigestFile = "test/data/cross_architecture_digests.txt";
const char* const kWriteVariable = "EMBEDDED_STEREO_WRITE_DIGESTS";

const char* architecture() {
#if defined(__x86_64__)
  return "x86_64";
#elif defined(__aarch64__)
  return "aarch64";
#elif defined(__arm__)
  return "arm";
#else
  return "other";
#endif
}

std::string sourceDir() {
  if (const char* env = std::getenv("EMBEDDED_STEREO_SOURCE_DIR")) {
    if (*env) return env;
  }
  return testing_support::sourceDir();
}

std::string regenerateHint() {
  return std::string("regenerate on x86-64 with ") + kWriteVariable + "=$PWD/" + kDigestFile +
         " cross_architecture_digest_test (from the repository root; the file's header says how), "
         "after checking that the change of output is intended";
}

// ---- inputs: integer arithmetic only ---------------------------------------------------------

uint32_t mix(uint32_t x, uint32_t y, uint32_t seed) {
  uint32_t h = seed * 0x9E3779B9u ^ (x * 0x85EBCA6Bu) ^ (y * 0xC2B2AE35u);
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return h;
}

// A surface of the scene: its footprint in the left image (pixels, [x0, x1) x [y0, y1)), its
// disparity in 1/16 pixel (d16 + d16_per_row * y / height: a plane slanted in y), its texture.
struct Layer {
  int x0, x1, y0, y1;
  int d16, d16_rows;  // disparity at row 0, and added over the whole height
  uint32_t seed;
};

struct Scene {
  int width, height;
  std::vector<Layer> layers;  // front (largest disparity) first; the last is the background
  // Regions of the background (left-image pixels): a low-texture one and a flat one.
  cv::Rect low_texture, flat;
};

Scene makeScene(int width, int height) {
  Scene s;
  s.width = width;
  s.height = height;
  s.layers.push_back({width / 2, width / 2 + width / 6, height / 2, height * 7 / 8, 16 * 21 + 8, 0, 3});
  s.layers.push_back({width / 4, width / 4 + width / 5, height / 4, height * 3 / 4, 16 * 14, 16 * 2, 2});
  s.layers.push_back({-(1 << 20), 1 << 20, 0, height, 16 * 4, 16 * 6, 1});
  s.low_texture = cv::Rect(width * 5 / 8, height / 8, width / 4, height / 4);
  s.flat = cv::Rect(width / 16, height * 5 / 8, width / 8, height / 4);
  return s;
}

int layerDisparity16(const Layer& l, int y, int height) { return l.d16 + l.d16_rows * y / height; }

// Grey level (0..255) of layer `l` at left-image position u16 (1/16 pixel), row y: a random
// texel per pixel, linearly interpolated between texels (rounded).
int texel(const Scene& s, const Layer& l, bool background, int u16, int y) {
  const int shifted = u16 + (1 << 24);  // positive, so that >> and & floor
  const int i = shifted >> 4, f = shifted & 15;
  const int a = static_cast<int>(mix(static_cast<uint32_t>(i), static_cast<uint32_t>(y), l.seed) & 255u);
  const int b = static_cast<int>(mix(static_cast<uint32_t>(i + 1), static_cast<uint32_t>(y), l.seed) & 255u);
  int v = (a * (16 - f) + b * f + 8) >> 4;
  if (background) {
    const int x = (u16 + 8) >> 4 < 0 ? 0 : (u16 + 8) >> 4;
    if (s.flat.contains(cv::Point(x, y))) return 140;
    if (s.low_texture.contains(cv::Point(x, y))) v = 96 + ((v - 128) / 32);
  }
  return v;
}

// The grey level each view sees at pixel (x, y) before noise: the front-most layer whose
// footprint covers the point.
int sceneValue(const Scene& s, bool right_view, int x, int y) {
  for (size_t k = 0; k < s.layers.size(); ++k) {
    const Layer& l = s.layers[k];
    if (y < l.y0 || y >= l.y1) continue;
    const int u16 = right_view ? 16 * x + layerDisparity16(l, y, s.height) : 16 * x;
    if (u16 < 16 * l.x0 || u16 >= 16 * l.x1) continue;
    return texel(s, l, k + 1 == s.layers.size(), u16, y);
  }
  return 0;
}

// A stereo pair of the scene: 8-bit, or 16-bit (grey * 257 plus low-bit noise). The right
// camera is slightly darker and both have a little noise.
void makePair(int width, int height, bool sixteen_bit, cv::Mat* left, cv::Mat* right) {
  const Scene s = makeScene(width, height);
  const int type = sixteen_bit ? CV_16UC1 : CV_8UC1;
  left->create(height, width, type);
  right->create(height, width, type);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const int l = sceneValue(s, false, x, y);
      const int r = sceneValue(s, true, x, y);
      const uint32_t nl = mix(static_cast<uint32_t>(x), static_cast<uint32_t>(y), 101);
      const uint32_t nr = mix(static_cast<uint32_t>(x), static_cast<uint32_t>(y), 202);
      if (sixteen_bit) {
        left->at<uint16_t>(y, x) = static_cast<uint16_t>(std::min(65535, l * 257 + static_cast<int>(nl % 128u)));
        right->at<uint16_t>(y, x) =
            static_cast<uint16_t>(std::min(65535, (r * 257 * 31) / 32 + 700 + static_cast<int>(nr % 384u)));
      } else {
        left->at<uint8_t>(y, x) = static_cast<uint8_t>(std::min(255, l + static_cast<int>(nl % 2u)));
        right->at<uint8_t>(y, x) = static_cast<uint8_t>(std::min(255, (r * 31) / 32 + 3 + static_cast<int>(nr % 3u)));
      }
    }
  }
}

struct Input {
  std::string name;
  cv::Mat left, right;
};

std::vector<Input> makeInputs() {
  std::vector<Input> inputs(3);
  inputs[0].name = "mono8_173x97";
  makePair(173, 97, false, &inputs[0].left, &inputs[0].right);
  inputs[1].name = "mono8_320x240";
  makePair(320, 240, false, &inputs[1].left, &inputs[1].right);
  inputs[2].name = "mono16_131x75";
  makePair(131, 75, true, &inputs[2].left, &inputs[2].right);
  return inputs;
}

// ---- digests -----------------------------------------------------------------------------

// FNV-1a 64 over the bytes of each row (cols * element size; no padding), rows in order.
uint64_t fnv1a64(const cv::Mat& m) {
  uint64_t h = 0xCBF29CE484222325ull;
  const size_t row_bytes = static_cast<size_t>(m.cols) * m.elemSize();
  for (int y = 0; y < m.rows; ++y) {
    const uint8_t* p = m.ptr<uint8_t>(y);
    for (size_t i = 0; i < row_bytes; ++i) {
      h ^= p[i];
      h *= 0x100000001B3ull;
    }
  }
  return h;
}

std::string typeName(int type) {
  switch (type) {
    case CV_8UC1: return "8U";
    case CV_16UC1: return "16U";
    case CV_16SC1: return "16S";
    case CV_32SC1: return "32S";
    case CV_32FC1: return "32F";
    default: return "type" + std::to_string(type);
  }
}

// "<type> <cols>x<rows> <digest>".
std::string describePlane(const cv::Mat& m) {
  char digest[17];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(fnv1a64(m)));
  return typeName(m.type()) + " " + std::to_string(m.cols) + "x" + std::to_string(m.rows) + " " + digest;
}

// NaNs of a float plane whose bits are not kInvalidDisparity's (the quiet NaN 0x7fc00000):
// made by arithmetic (0/0, inf - inf), whose sign differs between x86 and ARM.
int foreignNans(const cv::Mat& m) {
  if (m.depth() != CV_32F) return 0;
  const float canonical = std::numeric_limits<float>::quiet_NaN();
  uint32_t canonical_bits;
  std::memcpy(&canonical_bits, &canonical, 4);
  int n = 0;
  for (int y = 0; y < m.rows; ++y) {
    const float* p = m.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x) {
      uint32_t bits;
      std::memcpy(&bits, p + x, 4);
      if (p[x] != p[x] && bits != canonical_bits) ++n;
    }
  }
  return n;
}

// Digests by "<preset> <input> <backend> <plane>".
using Digests = std::map<std::string, std::string>;

struct EvidencePlane {
  const char* name;
  const cv::Mat MatchingEvidence::*plane;
};
const EvidencePlane kEvidencePlanes[] = {
    {"evidence.disparity", &MatchingEvidence::disparity},
    {"evidence.best_disparity", &MatchingEvidence::best_disparity},
    {"evidence.best_cost", &MatchingEvidence::best_cost},
    {"evidence.second_disparity", &MatchingEvidence::second_disparity},
    {"evidence.second_cost", &MatchingEvidence::second_cost},
    {"evidence.right_disparity", &MatchingEvidence::right_disparity},
    {"evidence.small_window_disparity", &MatchingEvidence::small_window_disparity},
    {"evidence.texture", &MatchingEvidence::texture},
};

void addPlane(const std::string& key, const cv::Mat& m, Digests* out) {
  if (m.empty()) return;
  const int foreign = foreignNans(m);
  EXPECT_EQ(foreign, 0) << key << ": " << foreign << " NaNs with bits other than kInvalidDisparity's "
                        << "(made by arithmetic: their sign differs between x86 and ARM)";
  (*out)[key] = describePlane(m);
}

// One backend on one input with one preset, as stereo_match runs it (backend configured with
// the filter's evidence request, then the filter); optional evidence planes the filter does not
// ask for (texture, small window) come from a second run that asks for every plane the
// backend can give. A backend that refuses the preset or the input gives "<key> refused".
void runCase(const std::string& key, const PresetOptions& preset, const Input& input,
             bool fpga, Digests* out) {
  auto makeBackend = [fpga]() -> std::unique_ptr<StereoBackend> {
    if (!fpga) return std::unique_ptr<StereoBackend>(new CpuBackend);
    std::unique_ptr<StereoBackend> b(new FpgaBackend);
    // fallback none: a frame that does not come from the device fails instead of passing as
    // the CPU backend's; a long timeout for emulators (qemu).
    const Status s = b->initialize({{"device", "model"}, {"fallback", "none"}, {"device_timeout", "60"}});
    EXPECT_TRUE(s.ok()) << s.message();
    return b;
  };
  ConfidenceFilter filter;
  Status s = filter.setOptions(preset.confidence);
  ASSERT_TRUE(s.ok()) << key << ": " << s.message();
  std::unique_ptr<StereoBackend> backend = makeBackend();
  const EvidenceRequest request = filter.evidenceRequest();
  const BackendCapabilities caps = backend->capabilities();
  s = backend->configure(preset.matcher, request);
  if (!s.ok() || (input.left.depth() == CV_16U && !caps.mono16)) {
    ASSERT_TRUE(fpga) << key << ": the CPU backend refuses: " << s.message();
    (*out)[key + " refused"] = "-";
    return;
  }
  MatchingEvidence evidence;
  s = backend->compute(input.left, input.right, &evidence);
  ASSERT_TRUE(s.ok()) << key << ": " << s.message();
  if (fpga) {
    ASSERT_EQ(evidence.backend, "fpga") << key << ": the frame did not come from the device";
  }
  cv::Mat disparity, confidence;
  ConfidenceStatistics statistics;
  s = filter.apply(evidence, &disparity, &confidence, &statistics);
  ASSERT_TRUE(s.ok()) << key << ": " << s.message();
  for (const EvidencePlane& p : kEvidencePlanes) addPlane(key + " " + p.name, evidence.*p.plane, out);
  addPlane(key + " filtered.disparity", disparity, out);
  addPlane(key + " filtered.confidence", confidence, out);
  addPlane(key + " filtered.filled", filter.filledMask(), out);
  addPlane(key + " filtered.left_right_offset", filter.leftRightOffset(), out);

  EvidenceRequest all = possibleEvidence(preset.matcher);
  all.small_window = all.small_window && caps.small_window;
  all.texture = all.texture && caps.texture;
  if ((all.small_window && !request.small_window) || (all.texture && !request.texture)) {
    std::unique_ptr<StereoBackend> full = makeBackend();
    s = full->configure(preset.matcher, all);
    ASSERT_TRUE(s.ok()) << key << " (every evidence plane): " << s.message();
    MatchingEvidence more;
    s = full->compute(input.left, input.right, &more);
    ASSERT_TRUE(s.ok()) << key << " (every evidence plane): " << s.message();
    for (const EvidencePlane& p : kEvidencePlanes) {
      const cv::Mat& a = evidence.*p.plane;
      const cv::Mat& b = more.*p.plane;
      if (a.empty()) {
        addPlane(key + " " + p.name, b, out);
      } else {
        // The planes of the first run must not depend on what else was asked for.
        EXPECT_EQ(describePlane(a), describePlane(b)) << key << " " << p.name
                                                      << " changes when more planes are asked for";
      }
    }
  }
}

struct Preset {
  std::string name;  // file name without .yaml
  PresetOptions options;
};

// Every matcher + confidence preset in config/ (affine_*.yaml are affine corrections).
std::vector<Preset> loadPresets() {
  std::vector<Preset> presets;
  const std::filesystem::path dir = std::filesystem::path(sourceDir()) / "config";
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().filename().string().rfind("affine_", 0) == 0) continue;
    files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    Preset p;
    p.name = f.stem().string();
    const Status s = testing_support::loadPresetOptions(f.string(), &p.options);
    EXPECT_TRUE(s.ok()) << s.message();
    if (s.ok()) presets.push_back(p);
  }
  return presets;
}

// Every case on this CPU with the kernel in use.
// The inputs' own digests come first ("input <name> scene left|right"): if an architecture
// differs there, the scene generator is at fault, not the matching.
Digests computeDigests(const std::vector<Preset>& presets, const std::vector<Input>& inputs, bool with_fpga) {
  Digests d;
  for (const Input& in : inputs) {
    d["input " + in.name + " scene left"] = describePlane(in.left);
    d["input " + in.name + " scene right"] = describePlane(in.right);
  }
  for (const Preset& p : presets) {
    for (const Input& in : inputs) {
      runCase(p.name + " " + in.name + " cpu", p.options, in, false, &d);
      if (with_fpga) runCase(p.name + " " + in.name + " fpga-model", p.options, in, true, &d);
    }
  }
  return d;
}

bool readDigests(const std::string& path, Digests* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot read " + path;
    return false;
  }
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    // <preset> <input> <backend> <plane> <type> <size> <digest>, or <preset> <input> <backend> refused -
    if (f.size() == 5 && f[3] == "refused") {
      (*out)[f[0] + " " + f[1] + " " + f[2] + " refused"] = f[4];
    } else if (f.size() == 7) {
      (*out)[f[0] + " " + f[1] + " " + f[2] + " " + f[3]] = f[4] + " " + f[5] + " " + f[6];
    } else {
      *error = path + ":" + std::to_string(number) + ": expected 7 fields: '" + line + "'";
      return false;
    }
  }
  return true;
}

void writeDigests(const std::string& path, const Digests& digests, const std::vector<std::string>& kernels) {
  std::ofstream out(path);
  ASSERT_TRUE(out.good()) << "cannot write " << path;
  out << "# Digests of every output plane of cross_architecture_digest_test (issue 19): for every\n"
         "# preset in config/ (but affine_*.yaml) and every input the test makes, the CPU backend\n"
         "# and the FPGA backend's `model` device (\"refused\" where it does not take the preset\n"
         "# or the input), each plane as FNV-1a 64 over the bytes of each row (no padding).\n"
         "# Every architecture and SIMD kernel must give exactly these bytes.\n"
         "# Written on "
      << architecture() << " with the kernels";
  for (const std::string& k : kernels) out << " " << k;
  out << " (all equal) by\n"
         "#   "
      << kWriteVariable << "=$PWD/" << kDigestFile
      << " \\\n"
         "#     .build_ws/devel/lib/embedded_stereo/cross_architecture_digest_test\n"
         "# from the repository root; regenerate so only when an output changes on purpose.\n"
         "# <preset> <input> <backend> <plane> <type> <cols>x<rows> <fnv1a64>\n"
         "# (\"input <input> scene left|right\": the input images themselves)\n";
  for (const auto& kv : digests) out << kv.first << " " << kv.second << "\n";
  ASSERT_TRUE(out.good()) << "cannot write " << path;
}

// Differences between two digest sets, one line each (at most `limit`).
std::vector<std::string> differences(const Digests& expected, const Digests& got, size_t limit = 40) {
  std::vector<std::string> lines;
  std::set<std::string> keys;
  for (const auto& kv : expected) keys.insert(kv.first);
  for (const auto& kv : got) keys.insert(kv.first);
  for (const std::string& k : keys) {
    const auto e = expected.find(k);
    const auto g = got.find(k);
    if (e != expected.end() && g != got.end() && e->second == g->second) continue;
    if (lines.size() == limit) {
      lines.push_back("...");
      break;
    }
    lines.push_back(k + ": expected " + (e == expected.end() ? "(none)" : e->second) + ", got " +
                    (g == got.end() ? "(none)" : g->second));
  }
  return lines;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += "\n  " + l;
  return s;
}

std::string presetOf(const std::string& key) { return key.substr(0, key.find(' ')); }

TEST(CrossArchitectureDigests, EveryPresetKernelAndTheFpgaModelGiveTheCommittedBytes) {
  const std::vector<Preset> presets = loadPresets();
  ASSERT_FALSE(presets.empty()) << "no presets in " << sourceDir() << "/config";
  const std::vector<Input> inputs = makeInputs();
  const std::vector<std::string> kernels = SadMatcher::availableSimd();
  ASSERT_FALSE(kernels.empty());

  // Every kernel of this CPU (the FPGA model once, with the first: its device does not use them).
  std::map<std::string, Digests> by_kernel;
  for (size_t k = 0; k < kernels.size(); ++k) {
    ASSERT_TRUE(SadMatcher::forceSimd(kernels[k]).ok()) << kernels[k];
    ASSERT_STREQ(SadMatcher::simdName(), kernels[k].c_str());
    by_kernel[kernels[k]] = computeDigests(presets, inputs, k == 0);
  }
  ASSERT_TRUE(SadMatcher::forceSimd("").ok());
  ASSERT_FALSE(HasFailure());

  // The kernels agree with each other (on everything but the FPGA model's cases)...
  Digests digests = by_kernel[kernels[0]];
  for (size_t k = 1; k < kernels.size(); ++k) {
    Digests cpu_only;
    for (const auto& kv : digests) {
      if (kv.first.find(" fpga-model ") == std::string::npos) cpu_only.insert(kv);
    }
    const std::vector<std::string> diff = differences(cpu_only, by_kernel[kernels[k]]);
    EXPECT_TRUE(diff.empty()) << "kernel " << kernels[k] << " differs from " << kernels[0] << ":"
                              << joined(diff);
  }
  // ... and the FPGA model with the CPU backend wherever it takes the case.
  int fpga_cases = 0;
  for (const auto& kv : digests) {
    const size_t at = kv.first.find(" fpga-model ");
    if (at == std::string::npos || kv.first.size() < 8 ||
        kv.first.compare(kv.first.size() - 8, 8, " refused") == 0) {
      continue;
    }
    const std::string cpu_key = kv.first.substr(0, at) + " cpu " + kv.first.substr(at + 12);
    const auto cpu = digests.find(cpu_key);
    ASSERT_TRUE(cpu != digests.end()) << cpu_key;
    EXPECT_EQ(kv.second, cpu->second) << kv.first << ": the FPGA model differs from the CPU backend";
    if (kv.first.find(" filtered.disparity") != std::string::npos) ++fpga_cases;
  }
  EXPECT_GE(fpga_cases, 2) << "the FPGA model must take default.yaml and dense.yaml at least";
  ASSERT_FALSE(HasFailure());

  const std::string golden_path = sourceDir() + "/" + kDigestFile;
  if (const char* write = std::getenv(kWriteVariable)) {
    writeDigests(write, digests, kernels);
    std::printf("wrote %zu digests to %s\n", digests.size(), write);
    return;
  }

  Digests golden;
  std::string error;
  ASSERT_TRUE(readDigests(golden_path, &golden, &error)) << error << "; " << regenerateHint();
  // Every preset in config/ has digests, and every preset in the file still exists.
  std::set<std::string> golden_presets, presets_here;
  for (const auto& kv : golden) {
    if (presetOf(kv.first) != "input") golden_presets.insert(presetOf(kv.first));
  }
  for (const Preset& p : presets) {
    presets_here.insert(p.name);
    EXPECT_TRUE(golden_presets.count(p.name))
        << "config/" << p.name << ".yaml has no digests in " << kDigestFile << ": " << regenerateHint();
  }
  for (const std::string& p : golden_presets) {
    EXPECT_TRUE(presets_here.count(p)) << kDigestFile << " has digests of config/" << p
                                       << ".yaml, which is gone: " << regenerateHint();
  }
  const std::vector<std::string> diff = differences(golden, digests);
  EXPECT_TRUE(diff.empty()) << diff.size() << " digest(s) on " << architecture()
                            << " differ from " << kDigestFile << ":" << joined(diff)
                            << "\nIf the output changed on purpose, " << regenerateHint()
                            << "; if only this architecture differs, it computes other bytes.";

  std::string kernel_list;
  for (const std::string& k : kernels) kernel_list += (kernel_list.empty() ? "" : "+") + k;
  std::printf("cross-architecture digests on %s, kernels %s: %zu presets x %zu inputs, %zu digests "
              "(FPGA model on %d cases) %s %s\n",
              architecture(), kernel_list.c_str(), presets.size(), inputs.size(), digests.size(),
              fpga_cases, diff.empty() ? "byte-identical to" : "DIFFER from", kDigestFile);
}

}  // namespace
}  // namespace embedded_stereo
