// Helpers of the tool tests: a temporary folder and running a tool's run*() entry point.
#pragma once

#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace embedded_stereo {
namespace tools {
namespace tool_testing {

// A fresh folder under the system temp dir, removed with everything in it at destruction.
class TemporaryFolder {
 public:
  explicit TemporaryFolder(const std::string& tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            (tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Output of one tool run.
struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

// Calls a tool entry point `run(argc, argv, out, err)` with argv = {tool, arguments...}.
inline ToolRun runTool(
    const std::function<int(int, const char* const*, std::ostream&, std::ostream&)>& run,
    const std::string& tool, const std::vector<std::string>& arguments) {
  std::vector<const char*> argv{tool.c_str()};
  for (const std::string& a : arguments) argv.push_back(a.c_str());
  std::ostringstream out, err;
  ToolRun result;
  result.exit_code = run(static_cast<int>(argv.size()), argv.data(), out, err);
  result.out = out.str();
  result.err = err.str();
  return result;
}

}  // namespace tool_testing
}  // namespace tools
}  // namespace embedded_stereo
