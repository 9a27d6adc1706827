// Run-time dispatch of row loops (the confidence checks, the FPGA driver's unpacking): GCC on
// x86 compiles each marked function twice (AVX2 and the baseline) and picks one at load time
// (ifunc), without -march flags.
// Both clones give identical results (no FMA contraction: the AVX2 clone does not enable FMA).
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define EMBEDDED_STEREO_ROW_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define EMBEDDED_STEREO_ROW_CLONES
#endif
