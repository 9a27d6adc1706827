// hw/synth.sh on the RTL core's default configuration (the limits of hw/registers.yaml, the
// disparities in parallel that the timing model assumes among them): yosys must map it into the
// M6's Spartan-3E S3E500 with every resource within the part's. Fails when a change to the core
// no longer fits. (The xc7 run is for the documentation; scripts need not repeat it here.)
#include <gtest/gtest.h>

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

}  // namespace
