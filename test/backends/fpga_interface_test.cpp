// The FPGA device interface has one source, hw/registers.yaml: the generated C++ header (the
// driver and the device model), the generated Verilog include (the RTL core) and the
// committed docs/fpga_interface.md must all say what it says.
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

#include "../support/test_data.h"
#include "embedded_stereo/hw/fpga_interface.h"

namespace embedded_stereo {
namespace fpga {
namespace {

std::string source(const std::string& path) { return testing_support::sourceDir() + "/" + path; }

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

YAML::Node spec() { return YAML::LoadFile(source("hw/registers.yaml")); }

// Runs the generator; returns its exit status.
int generate(const std::string& arguments) {
  const std::string command = "/usr/bin/python3 " + source("hw/generate_interface.py") + " " + arguments +
                              " > /dev/null 2>&1";
  return std::system(command.c_str());
}

TEST(FpgaInterface, TheHeaderHasEveryRegisterOfTheDescription) {
  const YAML::Node registers = spec()["registers"];
  ASSERT_EQ(registers.size(), sizeof(kRegisters) / sizeof(kRegisters[0]));
  for (size_t i = 0; i < registers.size(); ++i) {
    const std::string name = registers[i]["name"].as<std::string>();
    SCOPED_TRACE(name);
    EXPECT_EQ(kRegisters[i].name, name);
    EXPECT_EQ(kRegisters[i].offset, registers[i]["offset"].as<uint32_t>());
    const std::string access = registers[i]["access"].as<std::string>();
    EXPECT_EQ(kRegisters[i].access, access == "ro" ? 'r' : access == "rw" ? 'w' : 'c');
  }
  // A few by name, as the driver uses them.
  EXPECT_EQ(reg::CONTROL, 0x08u);
  EXPECT_EQ(reg::STATUS, 0x09u);
  EXPECT_EQ(bits::CONTROL_START, 0x0002);
  EXPECT_EQ(bits::STATUS_ERROR_CODE, 0xFF00);
  EXPECT_EQ(bits::STATUS_ERROR_CODE_SHIFT, 8);
}

TEST(FpgaInterface, TheHeaderHasTheDescriptionsLimitsTimingAndResultWords) {
  const YAML::Node s = spec();
  EXPECT_EQ(kMagic, s["device"]["magic"].as<int>());
  EXPECT_EQ(kVersion, s["device"]["version"].as<int>());
  EXPECT_EQ(kRegisterWords, s["device"]["register_words"].as<uint32_t>());
  EXPECT_EQ(kSramWords, s["device"]["sram_words"].as<uint32_t>());
  EXPECT_EQ(limits::kMaxWidth, s["limits"]["max_width"].as<int>());
  EXPECT_EQ(limits::kMaxWindow, s["limits"]["max_window"].as<int>());
  EXPECT_EQ(limits::kMaxRange, s["limits"]["max_range"].as<int>());
  EXPECT_EQ(limits::kParallelDisparities, s["limits"]["parallel_disparities"].as<int>());
  EXPECT_EQ(timing::kLogicClockHz, s["timing"]["logic_clock_hz"].as<double>());
  EXPECT_EQ(timing::kSramClockHz, s["timing"]["sram_clock_hz"].as<double>());
  EXPECT_EQ(timing::kSramBatch, s["timing"]["sram_batch"].as<int>());
  EXPECT_DOUBLE_EQ(timing::kCpuBusWordSeconds, s["timing"]["cpu_bus_word_ns"].as<double>() * 1e-9);
  EXPECT_EQ(result::kWordsPerPixel, s["memory"]["result_words_per_pixel"].as<int>());
  EXPECT_EQ(result::kNoCost, s["memory"]["no_cost"].as<int>());
  std::map<std::string, int> words;
  for (const YAML::Node& w : s["memory"]["result_words"]) words[w["name"].as<std::string>()] = w["word"].as<int>();
  EXPECT_EQ(words["INDICES"], result::INDICES);
  EXPECT_EQ(words["BEST_COST"], result::BEST_COST);
  EXPECT_EQ(words["SECOND_COST"], result::SECOND_COST);
  EXPECT_EQ(words["COST_MINUS"], result::COST_MINUS);
  EXPECT_EQ(words["COST_PLUS"], result::COST_PLUS);
  EXPECT_EQ(words["RIGHT"], result::RIGHT);
  EXPECT_EQ(error::BAD_MEMORY, 5);
}

TEST(FpgaInterface, TheVerilogIncludeHasEveryRegisterOfTheDescription) {
  const std::string verilog = readFile(EMBEDDED_STEREO_FPGA_VERILOG_INCLUDE);
  ASSERT_FALSE(verilog.empty()) << EMBEDDED_STEREO_FPGA_VERILOG_INCLUDE;
  for (const YAML::Node& r : spec()["registers"]) {
    char expected[128];
    std::snprintf(expected, sizeof(expected), "localparam [14:0] ES_REG_%s = 15'h%04X;",
                  r["name"].as<std::string>().c_str(), r["offset"].as<unsigned>());
    EXPECT_NE(verilog.find(expected), std::string::npos) << expected;
  }
  EXPECT_NE(verilog.find("localparam [15:0] ES_MAGIC = 16'h5AD5;"), std::string::npos);
}

TEST(FpgaInterface, TheDocumentationIsGeneratedFromTheDescription) {
  const std::string fresh = "/tmp/embedded_stereo_fpga_interface_" + std::to_string(::getpid()) + ".md";
  ASSERT_EQ(generate("--markdown " + fresh), 0);
  const std::string generated = readFile(fresh), committed = readFile(source("docs/fpga_interface.md"));
  std::remove(fresh.c_str());
  ASSERT_FALSE(generated.empty());
  EXPECT_TRUE(generated == committed)
      << "docs/fpga_interface.md is stale: run /usr/bin/python3 hw/generate_interface.py --markdown "
         "docs/fpga_interface.md (and edit hw/fpga_interface.md.in, never the generated file)";
  EXPECT_NE(committed.find("| `0x08` | `CONTROL` |"), std::string::npos);
}

TEST(FpgaInterface, TheGeneratorRefusesADescriptionThatContradictsItself) {
  const std::string broken = "/tmp/embedded_stereo_broken_" + std::to_string(::getpid()) + ".yaml";
  std::string text = readFile(source("hw/registers.yaml"));
  const std::string scratch = "{name: SCRATCH, offset: 0x27";
  ASSERT_NE(text.find(scratch), std::string::npos);
  text.replace(text.find(scratch), scratch.size(), "{name: SCRATCH, offset: 0x26");  // RESETS's
  std::ofstream(broken) << text;
  EXPECT_NE(generate("--spec " + broken + " --cpp /tmp/embedded_stereo_broken.h"), 0);
  std::remove(broken.c_str());
}

}  // namespace
}  // namespace fpga
}  // namespace embedded_stereo
