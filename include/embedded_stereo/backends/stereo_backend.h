// The interface every matching backend implements (CPU now, FPGA later), so nodelets and tools
// never depend on which one runs. Plugins derive from StereoBackend and are loaded with
// pluginlib (base class "embedded_stereo::StereoBackend").
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "embedded_stereo/core/matcher_options.h"
#include "embedded_stereo/core/matching_evidence.h"
#include "embedded_stereo/core/status.h"

namespace embedded_stereo {

// What a backend can do; configure() refuses options outside it.
struct BackendCapabilities {
  std::string name;                 // e.g. "cpu"
  int min_window_size = 3;          // odd, pixels
  int max_window_size = 21;         // odd, pixels
  int min_min_disparity = -1024;    // pixels
  int max_disparity = 1024;         // largest searchable disparity, pixels
  int max_disparity_range = 1024;   // disparities searched per pixel
  int max_width = 1 << 14;          // pixels
  int max_height = 1 << 14;         // pixels
  bool mono16 = true;               // accepts CV_16UC1 grey
  bool small_window = true;         // can produce small_window_disparity
  bool texture = true;              // can produce texture
  std::vector<Prefilter> prefilters{Prefilter::kNone, Prefilter::kGaussian, Prefilter::kLoG,
                                    Prefilter::kSobelX};
  std::vector<Subpixel> subpixel{Subpixel::kOff, Subpixel::kEquiangular, Subpixel::kParabola};
  // The thesis's SAD over the window unless a backend says more (the CPU backend does all), so
  // that a backend written before census and semi-global existed refuses them.
  std::vector<MatchingCost> costs{MatchingCost::kSad};
  std::vector<Aggregation> aggregations{Aggregation::kWindow};
  // Why costs or aggregations are limited (the refusal says it), e.g. what the FPGA core lacks.
  std::string matching_limit;
};

// Settings a backend takes once, before configure(), by name (values as text): the FPGA
// backend's device, fallback and device_timeout. The CPU backend takes none.
using BackendSettings = std::map<std::string, std::string>;

class StereoBackend;

// What initialize() made of the settings: the names it left out because the backend does not
// take them (a parameter file shared between backends names settings of another backend).
struct IgnoredSettings {
  std::vector<std::string> names;  // settings left out, in name order
  bool empty() const { return names.empty(); }
  // The caller's warning, with the settings `backend` does take: "backend 'cpu' takes no
  // setting 'device' (it takes none): ignored"; "" when none was left out.
  std::string describe(const StereoBackend& backend) const;
};

// A backend's health for diagnostics: level, a one-line summary and named values.
struct BackendStatus {
  enum Level { kOk = 0, kWarn = 1, kError = 2 };
  Level level = kOk;
  std::string summary = "ok";
  std::vector<std::pair<std::string, std::string>> values;
};

class StereoBackend {
 public:
  StereoBackend() = default;
  virtual ~StereoBackend() = default;
  StereoBackend(const StereoBackend&) = delete;
  StereoBackend& operator=(const StereoBackend&) = delete;

  virtual BackendCapabilities capabilities() const = 0;

  // The names of the settings this backend takes (none by default).
  virtual std::vector<std::string> settingNames() const { return {}; }

  // Applies backend-specific settings (call once, before configure()). A setting the backend
  // does not take is left out and listed in `ignored` (when given) for the caller to warn
  // about; a bad value of a setting it takes is an error naming it.
  Status initialize(const BackendSettings& settings, IgnoredSettings* ignored = nullptr);

  // Validates the options (validate() plus the capabilities) and applies them; on error the
  // backend keeps its previous configuration.
  Status configure(const MatcherOptions& options, const EvidenceRequest& request = {});

  // Matches grey images (CV_8UC1 or CV_16UC1, same size; not yet prefiltered: the backend
  // applies the configured prefilter) into `evidence`. Fails with the reason, never throws.
  virtual Status compute(const cv::Mat& left_grey, const cv::Mat& right_grey,
                         MatchingEvidence* evidence) = 0;

  const MatcherOptions& options() const { return options_; }
  const EvidenceRequest& request() const { return request_; }

  // Health and counters (the CPU backend: always ok). May be called from another thread.
  virtual BackendStatus status() const { return BackendStatus(); }

 protected:
  // Called by initialize() with the settings named by settingNames() only.
  virtual Status onInitialize(const BackendSettings& /*settings*/) { return Status::Ok(); }
  // Called by configure() after validation against the capabilities.
  virtual Status onConfigure(const MatcherOptions& options, const EvidenceRequest& request) = 0;

 private:
  MatcherOptions options_;
  EvidenceRequest request_;
};

// Checks options against capabilities (after validate()).
Status checkCapabilities(const MatcherOptions& options, const EvidenceRequest& request,
                         const BackendCapabilities& capabilities);

// Whether matching with `options` can give the requested optional planes at all, on any
// backend (configure() refuses with this reason): the small-window disparity needs the SAD
// block matcher at window_size >= 5, texture (the variance over the window) window_size >= 3.
Status checkEvidenceRequest(const MatcherOptions& options, const EvidenceRequest& request);
// Every optional plane that checkEvidenceRequest() allows with `options`.
EvidenceRequest possibleEvidence(const MatcherOptions& options);

}  // namespace embedded_stereo
