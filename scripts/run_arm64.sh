#!/usr/bin/env bash
# Runs one of the aarch64 programs that scripts/test_arm64.sh built (.build_arm64/ws/devel/lib/
# embedded_stereo: stereo_match, stereo_benchmark, fpga_emulator, evaluate, the gtests, ...)
# under qemu-aarch64 with the arm64 sysroot, on files of this machine:
#   scripts/run_arm64.sh stereo_match --left L.png --right R.png --output d.pfm --config config/outdoor_dense.yaml
#   scripts/run_arm64.sh sad_matcher_test --gtest_filter='*Simd*'
#   scripts/run_arm64.sh PATH/TO/AARCH64/PROGRAM ARGS...
# Relative paths in the arguments are the caller's (it runs in the current folder). A program
# that starts fpga_emulator (stereo_benchmark's FPGA section) is given one that runs through
# qemu too (EMBEDDED_STEREO_FPGA_EMULATOR_COMMAND). The exit status is the program's.
set -euo pipefail
export PATH=/usr/bin:$PATH

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$REPO/.build_arm64"
BIN="$OUT/ws/devel/lib/embedded_stereo"

if [[ $# -lt 1 || "$1" == "-h" || "$1" == "--help" ]]; then
  echo "usage: scripts/run_arm64.sh PROGRAM [ARGS...]   (PROGRAM: a name in $BIN, or a path)" >&2
  [[ -d "$BIN" ]] && echo "programs: $(find "$BIN" -maxdepth 1 -type f -executable ! -name '*.py' -printf '%f ' | tr ' ' '\n' | sort | tr '\n' ' ')" >&2
  exit 2
fi
if [[ ! -e "$OUT/sysroot" ]] || ! command -v qemu-aarch64 >/dev/null; then
  echo "run_arm64: no arm64 build here: run scripts/test_arm64.sh first" >&2
  exit 2
fi
SYSROOT="$(readlink -f "$OUT/sysroot")"
program="$1"
shift
if [[ "$program" != */* ]]; then
  program="$BIN/$program"
fi
if [[ ! -f "$program" ]]; then
  echo "run_arm64: no program $program (scripts/test_arm64.sh builds them)" >&2
  exit 2
fi

# The emulator a program starts: a script beside the build that runs fpga_emulator through
# qemu (a program under qemu-user cannot start an aarch64 program itself: no binfmt_misc).
wrapper="$OUT/fpga_emulator_through_qemu.sh"
if [[ -x "$BIN/fpga_emulator" ]]; then
  printf '#!/bin/sh\nexec qemu-aarch64 -L "%s" "%s" "$@"\n' "$SYSROOT" "$BIN/fpga_emulator" > "$wrapper.tmp.$$"
  chmod +x "$wrapper.tmp.$$"
  mv -f "$wrapper.tmp.$$" "$wrapper"
  export EMBEDDED_STEREO_FPGA_EMULATOR_COMMAND="$wrapper"
fi
exec qemu-aarch64 -L "$SYSROOT" "$program" "$@"
