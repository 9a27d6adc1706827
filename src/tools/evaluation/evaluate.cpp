// evaluate: scenes x configurations -> tables, images, point clouds, plots and report.html.
#include "embedded_stereo/tools/evaluate.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <vector>

#include "embedded_stereo/tools/disparity_file.h"
#include "evaluation/evaluation_html.h"
#include "bag/recorded_disparity.h"
#include "evaluation/scene_evaluation.h"
#include "embedded_stereo/tools/stereo_match.h"
#include "evaluation/thesis_reproduction.h"

namespace embedded_stereo {
namespace tools {
namespace {

struct EvaluateArguments {
  std::vector<std::string> scene_dirs, configs, disparity_files;
  std::string left, right, gt, output, thesis_scene, plot_script;
  std::string bag, topic = "/stereo/disparity";
  double gt_scale = 1.0, cx_offset = 0.0;
  int max_frames = 10;
  bool builtins = true, plots = true, help = false;
  SceneOutputOptions scene_output;
};

bool fileExists(const std::string& p) { return std::ifstream(p).good(); }

Status parseArguments(int argc, const char* const* argv, EvaluateArguments* a) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      a->help = true;
      return Status::Ok();
    }
    if (arg.rfind("--", 0) != 0) {
      a->scene_dirs.push_back(arg);
      continue;
    }
    const std::string flag = arg.substr(2);
    if (flag == "no-builtins") { a->builtins = false; continue; }
    if (flag == "no-plots") { a->plots = false; continue; }
    if (flag == "no-images") { a->scene_output.images = false; continue; }
    if (flag == "no-ply") { a->scene_output.ply = false; continue; }
    if (flag == "no-window-sweep") { a->scene_output.window_sweep = false; continue; }
    if (i + 1 >= argc) return Status::Error("--" + flag + " needs a value (see --help)");
    const std::string value = argv[++i];
    Status s;
    if (flag == "scene") a->scene_dirs.push_back(value);
    else if (flag == "config") a->configs.push_back(value);
    else if (flag == "left") a->left = value;
    else if (flag == "right") a->right = value;
    else if (flag == "gt") a->gt = value;
    else if (flag == "gt-scale") s = parseDouble("--gt-scale", value, &a->gt_scale);
    else if (flag == "output") a->output = value;
    else if (flag == "thesis-tables") a->thesis_scene = value;
    else if (flag == "plot-script") a->plot_script = value;
    else if (flag == "bag") a->bag = value;
    else if (flag == "topic") a->topic = value;
    else if (flag == "cx-offset") s = parseDouble("--cx-offset", value, &a->cx_offset);
    else if (flag == "max-frames") s = parseInt("--max-frames", value, &a->max_frames);
    else if (flag == "disparity") a->disparity_files.push_back(value);
    else if (flag == "ply-focal") s = parseDouble("--ply-focal", value, &a->scene_output.ply_focal);
    else if (flag == "ply-baseline") s = parseDouble("--ply-baseline", value, &a->scene_output.ply_baseline);
    else return Status::Error("unknown flag '--" + flag + "' (see --help)");
    if (!s.ok()) return s;
  }
  if (a->output.empty()) return Status::Error("--output DIR is required");
  const bool pair = !a->left.empty() || !a->right.empty() || !a->gt.empty();
  if (pair && (a->left.empty() || a->right.empty() || a->gt.empty())) {
    return Status::Error("--left, --right and --gt go together");
  }
  if (a->thesis_scene.empty() && a->scene_dirs.empty() && !pair) {
    return Status::Error("give scene folders, --left/--right/--gt, or --thesis-tables SCENE");
  }
  const size_t scenes = a->scene_dirs.size() + (pair ? 1 : 0);
  if ((!a->bag.empty() || !a->disparity_files.empty()) && scenes != 1) {
    return Status::Error("--bag and --disparity evaluate recorded maps against exactly one scene");
  }
  if (a->max_frames < 1) return Status::Error("--max-frames must be >= 1");
  return Status::Ok();
}

// The plot script: --plot-script, ./scripts/, beside the executable (install space), or beside
// the sources of a catkin workspace (devel/lib/embedded_stereo/evaluate -> src/embedded_stereo/scripts).
std::string findPlotScript(const std::string& given) {
  if (!given.empty()) return given;
  std::vector<std::string> candidates{"scripts/plot_evaluation.py"};
  char exe[4096];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    std::string dir(exe, n);
    dir = dir.substr(0, dir.find_last_of('/'));
    candidates.push_back(dir + "/plot_evaluation.py");  // install space: lib/embedded_stereo/
    candidates.push_back(dir + "/../../../src/embedded_stereo/scripts/plot_evaluation.py");
    candidates.push_back(dir + "/../../scripts/plot_evaluation.py");
  }
  for (const std::string& c : candidates) {
    if (fileExists(c)) return c;
  }
  return "";
}

std::vector<std::string> runPlots(const EvaluateArguments& a, std::ostream& out) {
  const std::string script = findPlotScript(a.plot_script);
  if (script.empty()) {
    out << "plots skipped: scripts/plot_evaluation.py not found (give --plot-script)\n";
    return {};
  }
  const std::string command = "/usr/bin/python3 '" + script + "' '" + a.output + "' > '" +
                              a.output + "/plots.log' 2>&1";
  if (std::system(command.c_str()) != 0) {
    out << "plots failed (python3-matplotlib missing?): see " << a.output << "/plots.log\n";
    return {};
  }
  std::vector<std::string> plots;
  for (const char* p : {"plots/window_size.png", "plots/error_vs_min_sad.png",
                        "plots/sparsification.png", "plots/bad_pixels.png"}) {
    if (fileExists(a.output + "/" + p)) plots.push_back(p);
  }
  return plots;
}

const char* kNotes =
    "<p>Rates: <b>bad&gt;1</b> is the Middlebury v2 rate (|d &minus; gt| &gt; 1 px, a missing "
    "pixel counts as bad); <b>D1</b> is KITTI 2015's rate (|d &minus; gt| &gt; 3 px and &gt; 5 % "
    "of gt, a missing pixel counts as bad); <b>among valid</b> counts only pixels with a "
    "disparity. "
    "<b>thesis count</b>: pixels with known ground truth and |d &minus; gt| &ge; 1 px (thesis "
    "Tables 5-x, 6-x). Full tables: metrics.csv / metrics.json, confidence.csv, "
    "sparsification.csv, error_profile.csv, window_sweep.csv.</p>";

}  // namespace

std::string evaluateUsage() {
  return "usage: evaluate [SCENE_DIR ...] [--scene DIR] [--left L --right R --gt GT --gt-scale S]\n"
         "                [--config PRESET.yaml ...] [--no-builtins] --output DIR\n"
         "                [--no-plots] [--no-images] [--no-ply] [--no-window-sweep]\n"
         "                [--ply-focal PX] [--ply-baseline B] [--plot-script PATH]\n"
         "                [--bag FILE.bag [--topic /stereo/disparity] [--cx-offset PX] [--max-frames N]]\n"
         "                [--disparity FILE.pfm|FILE.png ...]   (recorded maps; one scene only)\n"
         "       evaluate --thesis-tables TSUKUBA_DIR --output DIR   (writes DIR/thesis_reproduction.md)\n"
         "Scene folders hold scene.yaml (as ../shared/data/middlebury/* and outdoor/*).\n"
         "Configurations: the built-ins (sad7_plain, defaults, sad7_minwindow_nearest, opencv_bm,\n"
         "opencv_sgbm) and one per --config preset (keys: the option names of stereo_match\n"
         "--help). Writes metrics.csv, metrics.json (Middlebury bad rates and KITTI's D1 per\n"
         "region), confidence.csv, sparsification.csv, error_profile.csv, window_sweep.csv,\n"
         "images/, ply/, plots/ and report.html into --output.\n";
}

int runEvaluate(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  EvaluateArguments a;
  Status s = parseArguments(argc, argv, &a);
  if (a.help) {
    out << evaluateUsage();
    return kExitOk;
  }
  if (!s.ok()) {
    err << "evaluate: " << s.message() << "\n" << evaluateUsage();
    return kExitBadUsage;
  }
  ::mkdir(a.output.c_str(), 0755);
  if (!fileExists(a.output + "/.") ) {
    err << "evaluate: cannot create output folder " << a.output << "\n";
    return kExitFailure;
  }
  if (!a.thesis_scene.empty()) {
    EvaluationScene scene;
    PreparedScene prepared;
    std::vector<ThesisComparison> rows;
    s = loadSceneFolder(a.thesis_scene, &scene);
    if (s.ok()) s = prepareScene(std::move(scene), &prepared);
    if (s.ok()) s = computeThesisComparisons(prepared, &rows);
    if (s.ok()) s = writeThesisReproduction(a.output + "/thesis_reproduction.md", prepared, rows);
    if (!s.ok()) {
      err << "evaluate: " << s.message() << "\n";
      return kExitFailure;
    }
    out << "wrote " << a.output << "/thesis_reproduction.md\n";
    return kExitOk;
  }
  std::vector<EvaluationConfiguration> configurations;
  for (const EvaluationConfiguration& c : builtInConfigurations()) {
    if (a.builtins || c.kind != MatcherKind::kEmbeddedStereo) configurations.push_back(c);
  }
  for (const std::string& path : a.configs) {
    EvaluationConfiguration c;
    s = loadConfigurationFile(path, &c);
    if (!s.ok()) {
      err << "evaluate: " << s.message() << "\n";
      return kExitBadUsage;
    }
    configurations.push_back(c);
  }
  // Recorded maps: every frame of --bag, every --disparity file.
  if (!a.bag.empty()) {
    std::vector<cv::Mat> frames;
    s = readBagDisparities(a.bag, a.topic, a.cx_offset, a.max_frames, &frames);
    if (!s.ok()) {
      err << "evaluate: " << s.message() << "\n";
      return kExitFailure;
    }
    for (size_t i = 0; i < frames.size(); ++i) {
      EvaluationConfiguration c;
      c.name = "bag_frame" + std::to_string(i);
      c.kind = MatcherKind::kRecorded;
      c.recorded_disparity = frames[i];
      configurations.push_back(c);
    }
  }
  for (const std::string& path : a.disparity_files) {
    EvaluationConfiguration c;
    const std::string file = path.substr(path.find_last_of('/') + 1);
    c.name = "file_" + file.substr(0, file.find_last_of('.'));
    c.kind = MatcherKind::kRecorded;
    s = readDisparityFile(path, &c.recorded_disparity);
    if (!s.ok()) {
      err << "evaluate: " << s.message() << "\n";
      return kExitFailure;
    }
    configurations.push_back(c);
  }
  std::vector<EvaluationScene> scenes;
  for (const std::string& dir : a.scene_dirs) {
    EvaluationScene scene;
    s = loadSceneFolder(dir, &scene);
    if (!s.ok()) {
      err << "evaluate: " << s.message() << "\n";
      return kExitFailure;
    }
    scenes.push_back(std::move(scene));
  }
  if (!a.left.empty()) {
    EvaluationScene scene;
    s = loadScenePair(a.left, a.right, a.gt, a.gt_scale, &scene);
    if (!s.ok()) {
      err << "evaluate: " << s.message() << "\n";
      return kExitFailure;
    }
    scenes.push_back(std::move(scene));
  }
  EvaluationTables tables;
  std::vector<ReportScene> report;
  a.scene_output.directory = a.output;
  for (EvaluationScene& scene : scenes) {
    PreparedScene prepared;
    s = prepareScene(std::move(scene), &prepared);
    ReportScene section;
    if (s.ok()) {
      out << "scene " << prepared.scene.name << " (disparities 0.." << prepared.disparity_range - 1
          << ")\n";
      s = evaluateScene(prepared, configurations, a.scene_output, &tables, &section, out);
    }
    if (!s.ok()) {
      err << "evaluate: " << s.message() << "\n";
      return kExitFailure;
    }
    report.push_back(std::move(section));
  }
  s = writeEvaluationTables(tables, a.output);
  std::vector<std::string> plots;
  if (s.ok() && a.plots) plots = runPlots(a, out);
  if (s.ok()) s = writeHtmlReport(a.output, report, plots, kNotes);
  if (!s.ok()) {
    err << "evaluate: " << s.message() << "\n";
    return kExitFailure;
  }
  out << "wrote " << a.output << "/report.html\n";
  return kExitOk;
}

}  // namespace tools
}  // namespace embedded_stereo
