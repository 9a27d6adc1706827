#include "cli/yaml_document.h"

#include <sstream>
#include <vector>

#include <yaml-cpp/anchor.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

namespace embedded_stereo {
namespace tools {
namespace {

// Records where each document starts and whether anything but a null was read.
class DocumentProbe : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark.pos); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override { content = true; }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {
    content = true;
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    content = true;
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    content = true;
  }
  void OnMapEnd() override {}

  std::vector<int> starts;
  bool content = false;
};

// Whether `text` holds anything but whitespace and comments.
bool hasContent(const std::string& text) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first != std::string::npos && line[first] != '#') return true;
  }
  return false;
}

}  // namespace

Status loadSingleYamlDocument(const std::string& text, const std::string& source, YAML::Node* root) {
  try {
    // Count the documents with a bounded number of parser steps: a step that starts at the
    // same place as the one before made no progress (yaml-cpp 0.7 would repeat it forever).
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    DocumentProbe probe;
    int documents = 0;
    while (documents < 3 && parser.HandleNextDocument(probe)) {
      ++documents;
      const size_t n = probe.starts.size();
      if (n >= 2 && probe.starts[n - 1] == probe.starts[n - 2]) {
        return Status::Error(source + ": not valid YAML (the parser stops at offset " +
                             std::to_string(probe.starts.back()) + ")");
      }
    }
    if (documents > 1) {
      return Status::Error(source + ": holds " + std::string(documents > 2 ? "3 or more" : "2") +
                           " YAML documents (--- separated); the file must hold one");
    }
    if (hasContent(text) && !probe.content) {
      return Status::Error(source + ": not valid YAML (nothing could be read from it)");
    }
    *root = documents == 0 ? YAML::Node() : YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Status::Error(source + ": not valid YAML: " + e.what());
  }
  return Status::Ok();
}

}  // namespace tools
}  // namespace embedded_stereo
