// hw/synth.sh on the RTL core's default configuration (the limits of hw/registers.yaml, the
// disparities in parallel that the timing model assumes among them): yosys must map it into the
// M6's Spartan-3E S3E500 with every resource within the part's. Fails when a change to the core
// no longer fits. (The xc7 run is for the documentation; scripts need not repeat it here.)
//
// hw/pnr.sh ice40: nextpnr-ice40 places and routes the RTL core's pass and compact datapath
// (the device's lanes and largest window, without multipliers: the logic the
// NoMultiplierRtlCore co-simulation checks) on a Lattice iCE40 HX8K, whose fabric is no faster
// than the Spartan-3E's, and its timing analysis must give 50 MHz or more (the M6's logic
// clock, hw/registers.yaml's timing.logic_clock_hz). Fails when a change to the datapath makes
// it slower, or when it no longer routes.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "embedded_stereo/hw/fpga_interface.h"

namespace {

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

TEST(FpgaSynthesis, TheDefaultCoreFitsTheS3E500) {
  const std::string out = "/tmp/embedded_stereo_synthesis_" + std::to_string(::getpid());
  const std::string command = "bash " EMBEDDED_STEREO_SOURCE_DIR "/hw/synth.sh xc3se " + out + " > " + out + ".txt 2>&1";
  const int status = std::system(command.c_str());
  const std::string table = readFile(out + "/resources_xc3se.md");
  const std::string log = readFile(out + ".txt");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the default core does not fit the S3E500 (1) or yosys failed (2):\n" << log;
  EXPECT_NE(table.find("Fits the Spartan-3E XC3S500E: yes."), std::string::npos) << table;
  // The synthesized core is the one the timing model describes: its lanes come from the
  // generated include (ES_PARALLEL_DISPARITIES), the one value the timing model uses too.
  const std::string include = readFile(out + "/fpga_interface.vh");
  EXPECT_NE(include.find("ES_PARALLEL_DISPARITIES = " + std::to_string(embedded_stereo::fpga::limits::kParallelDisparities) + ";"),
            std::string::npos);
  std::printf("%s", table.c_str());
  std::system(("rm -rf " + out + " " + out + ".txt").c_str());
}

// The number after `key=` on `line`, or -1.
double field(const std::string& line, const std::string& key) {
  const size_t at = line.find(key + "=");
  if (at == std::string::npos) return -1;
  return std::atof(line.c_str() + at + key.size() + 1);
}

TEST(FpgaPlaceAndRoute, TheDatapathClosesAt50MHzOnAnIce40) {
  const std::string out = "/tmp/embedded_stereo_pnr_" + std::to_string(::getpid());
  const std::string command = "bash " EMBEDDED_STEREO_SOURCE_DIR "/hw/pnr.sh ice40 " + out + " > " + out + ".txt 2>&1";
  const int status = std::system(command.c_str());
  const std::string log = readFile(out + ".txt");
  ASSERT_TRUE(WIFEXITED(status)) << log;
  ASSERT_NE(WEXITSTATUS(status), 2) << "yosys or nextpnr-ice40 failed:\n" << log;
  const std::string report = readFile(out + "/pnr_ice40.txt");
  const size_t at = report.find("pnr: ice40 hx8k datapath ");
  ASSERT_NE(at, std::string::npos) << log;
  const std::string line = report.substr(at, report.find('\n', at) - at);
  const double fmax = field(line, "fmax_mhz");
  EXPECT_GE(fmax, embedded_stereo::fpga::timing::kLogicClockHz / 1e6) << line;
  EXPECT_EQ(WEXITSTATUS(status), fmax >= embedded_stereo::fpga::timing::kLogicClockHz / 1e6 ? 0 : 1) << log;
  // what was placed is the device's configuration
  EXPECT_EQ(field(line, "lanes"), embedded_stereo::fpga::limits::kParallelDisparities) << line;
  EXPECT_EQ(field(line, "window"), embedded_stereo::fpga::limits::kMaxWindow) << line;
  std::printf("%s", report.c_str());
  std::system(("rm -rf " + out + " " + out + ".txt").c_str());
}

}  // namespace
