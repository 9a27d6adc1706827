// Code compiled for AVX2 runs only where the CPU has it. The AVX2 kernels' translation units
// (built with -mavx2, see cmake/core_libraries.cmake) also instantiate inline OpenCV and
// standard-library functions, and the linker keeps one copy of each: had it kept an AVX2 copy,
// baseline code would call it, and a CPU without AVX2 would stop on an illegal instruction
// that the run-time dispatch cannot prevent (and that no test on an AVX2 machine would see).
// This disassembles the library that holds the kernels and checks that no function outside
// code named for AVX2 (the kernels' avx2 namespaces, *Avx2 helpers, OpenCV's cv::hal_AVX2)
// holds an instruction beyond the x86-64 baseline (SSE2): VEX or EVEX encoded ones, and the
// SSE3, SSSE3, SSE4, POPCNT and BMI ones that -mavx2 and the kernels' other flags enable.
#include <dlfcn.h>

#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "embedded_stereo/core/sad_matcher.h"

namespace embedded_stereo {
namespace {

#if defined(__x86_64__)  // the helpers of the x86-64 check (unused, and warned about, elsewhere)
// Beyond SSE2, without a "v" (VEX) form: SSE3, SSSE3, SSE4.1, SSE4.2, POPCNT, LZCNT, BMI1/2.
const std::set<std::string>& beyondBaseline() {
  static const std::set<std::string> names{
      "addsubps", "addsubpd", "haddps", "haddpd", "hsubps", "hsubpd", "lddqu", "movddup",
      "movshdup", "movsldup", "pshufb", "palignr", "pabsb", "pabsw", "pabsd", "phaddw", "phaddd",
      "phaddsw", "phsubw", "phsubd", "phsubsw", "pmaddubsw", "pmulhrsw", "psignb", "psignw",
      "psignd", "pblendvb", "pblendw", "blendps", "blendpd", "blendvps", "blendvpd", "pminsb",
      "pminsd", "pminuw", "pminud", "pmaxsb", "pmaxsd", "pmaxuw", "pmaxud", "pmovsxbw",
      "pmovsxbd", "pmovsxbq", "pmovsxwd", "pmovsxwq", "pmovsxdq", "pmovzxbw", "pmovzxbd",
      "pmovzxbq", "pmovzxwd", "pmovzxwq", "pmovzxdq", "ptest", "pextrb", "pextrd", "pextrq",
      "pinsrb", "pinsrd", "pinsrq", "pmulld", "pmuldq", "packusdw", "pcmpeqq", "pcmpgtq",
      "roundps", "roundpd", "roundss", "roundsd", "dpps", "dppd", "insertps", "extractps",
      "mpsadbw", "phminposuw", "movntdqa", "pcmpestri", "pcmpestrm", "pcmpistri", "pcmpistrm",
      "crc32b", "crc32w", "crc32l", "crc32q", "popcnt", "lzcnt", "tzcnt", "andn", "bextr",
      "blsi", "blsmsk", "blsr", "bzhi", "mulx", "pdep", "pext", "rorx", "sarx", "shlx", "shrx"};
  return names;
}

// The kernels' namespaces (avx2, avx2_cost_volume), *Avx2 helpers, OpenCV's cv::hal_AVX2.
bool namedForAvx2(const std::string& function) {
  for (const char* name : {"avx2", "Avx2", "AVX2"}) {
    if (function.find(name) != std::string::npos) return true;
  }
  return false;
}

// "0000000000012340 <name>:" starts a function.
bool functionHeader(const std::string& line, std::string* name) {
  const size_t open = line.find(" <");
  if (open == std::string::npos || open == 0 || line.size() < open + 4 ||
      line.compare(line.size() - 2, 2, ">:") != 0) {
    return false;
  }
  if (line.find_first_not_of("0123456789abcdef") != open) return false;
  *name = line.substr(open + 2, line.size() - open - 4);
  return true;
}
#endif

TEST(SimdKernels, NoCodeBeyondTheBaselineOutsideTheAvx2Kernels) {
#if !defined(__x86_64__)
  GTEST_SKIP() << "x86-64 only: other targets build no AVX2 kernel";
#else
  Dl_info info;
  ASSERT_NE(dladdr(reinterpret_cast<void*>(&SadMatcher::simdName), &info), 0);
  ASSERT_NE(info.dli_fname, nullptr);
  const std::string library = info.dli_fname;  // libembedded_stereo_core.so, or this test
  const std::string command = "objdump -d -C --no-show-raw-insn '" + library + "' 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  ASSERT_TRUE(pipe) << command;
  std::string function, line;
  std::map<std::string, std::string> offending;  // function -> its first such instruction
  int instructions = 0;
  std::set<std::string> avx2_functions_with_ymm;
  char buffer[4096];
  while (fgets(buffer, sizeof buffer, pipe.get()) != nullptr) {
    line = buffer;
    if (!line.empty() && line.back() == '\n') line.pop_back();
    if (functionHeader(line, &function)) continue;
    const size_t tab = line.find('\t');
    if (tab == std::string::npos || function.empty()) continue;
    std::istringstream words(line.substr(tab + 1));
    std::string mnemonic, operands;
    words >> mnemonic;
    for (const char* prefix : {"lock", "rep", "repz", "repnz", "notrack", "data16", "cs", "ds", "bnd"}) {
      if (mnemonic == prefix) words >> mnemonic;
    }
    std::getline(words, operands);
    ++instructions;
    const bool vector_register = operands.find("%xmm") != std::string::npos ||
                                 operands.find("%ymm") != std::string::npos ||
                                 operands.find("%zmm") != std::string::npos;
    if (namedForAvx2(function)) {
      if (operands.find("%ymm") != std::string::npos) avx2_functions_with_ymm.insert(function);
      continue;
    }
    const bool vex = mnemonic.size() > 1 && mnemonic[0] == 'v' && vector_register;
    if ((vex || beyondBaseline().count(mnemonic) > 0) && offending.count(function) == 0) {
      offending[function] = mnemonic + operands;
    }
  }
  ASSERT_GT(instructions, 1000) << "no disassembly of " << library << " (is objdump installed?)";
  // Not vacuous: the AVX2 kernels are in this library and the parse sees their ymm code.
  EXPECT_FALSE(avx2_functions_with_ymm.empty()) << "no AVX2 kernel found in " << library;
  std::ostringstream list;
  int shown = 0;
  for (const auto& f : offending) {
    if (shown++ < 20) list << "\n  " << f.first << ": " << f.second;
  }
  EXPECT_TRUE(offending.empty()) << offending.size() << " function(s) of " << library
                                 << " outside the AVX2 kernels use instructions beyond SSE2:"
                                 << list.str();
#endif
}

}  // namespace
}  // namespace embedded_stereo
