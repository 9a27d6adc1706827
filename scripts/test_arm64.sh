#!/usr/bin/env bash
# The aarch64 (arm64) build and its tests under qemu (issue 19):
#   1. installs what it needs (apt): the native build's packages (scripts/install_deps.sh:
#      catkin's and gencpp's Python, verilator), Debian 12's cross compiler
#      (g++-aarch64-linux-gnu), qemu-user and mmdebstrap;
#   2. makes or reuses the arm64 sysroot of Debian's own arm64 packages (scripts/arm64_sysroot.sh:
#      ROS, OpenCV, yaml-cpp, GoogleTest, Eigen; kept outside the clone, in /var/cache);
#   3. cross-builds the whole package in .build_arm64/ws (scripts/build.sh with
#      cmake/toolchain_aarch64.cmake): every layer (core, backends with the FPGA backend and its
#      Verilated RTL core, capture, ROS conversions, nodelets, plugins, tools, benchmark), every
#      gtest and the rostests' nodes (`all tests`);
#   4. checks that the programs and libraries it built are aarch64 ELF files (one case);
#   5. runs under qemu-aarch64 (qemu-user, `-L sysroot`: no binfmt_misc, no chroot) every gtest
#      of test/{core,backends,capture,ros,tools} (none needs a ROS master; the rostests do and
#      stay x86-only) but those of X86_ONLY below, one after the other, each with a time limit.
#      The FPGA tests start fpga_emulator through qemu too (cmake/core_libraries.cmake);
#   6. runs stereo_match on both architectures for every preset and the FPGA model device: the
#      .pfm files must be byte-identical (one case each).
# Counts the cases of the result files (.build_arm64/test_results, or
# $EMBEDDED_STEREO_ARM64_RESULTS), prints each failure, then "test_arm64: N skipped" and, last,
# "N passed, N failed". Exits non-zero if a case failed, the build failed or nothing ran.
#   scripts/test_arm64.sh                  (scripts/run_arm64.sh PROGRAM ARGS... runs one program)
# A new test/<layer>/.../*_test.cpp is built and run here with no change to this script.
# Times measured here (2 cores): the cross tools' apt install 35 s; the sysroot 100 s fresh,
# 2 s reused; the cross build from clean 7.6 minutes (14 with another build on the same cores),
# 22 s when nothing changed; the gtests under qemu 7.7 to 8.2 minutes. A fresh machine's whole
# run: 17 minutes (README, "On an ARM computer").
set -euo pipefail
export PATH=/usr/bin:$PATH
export ROS_HOSTNAME=localhost
export DEBIAN_FRONTEND=noninteractive

REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
OUT="$REPO/.build_arm64"
WS="$OUT/ws"
RESULTS="${EMBEDDED_STEREO_ARM64_RESULTS:-$OUT/test_results}"
LOGS="$OUT/test_logs"
BIN="$WS/devel/lib/embedded_stereo"
# Time limit of one gtest binary under qemu, seconds.
TEST_TIMEOUT="${EMBEDDED_STEREO_ARM64_TEST_TIMEOUT:-600}"
export ROS_HOME="${ROS_HOME:-$OUT/ros_home}"

# Gtests that run on x86 only (scripts/test.sh), each with the reason: [name]="why". Only the
# synthesis and place and route, which run build-machine tools. The rest of the suite takes 8
# minutes under qemu here (qemu runs this code 5-20x slower than the host), the *_quality_test
# ones on full-size real scenes included (50 s of it). Were the time short, they would be the
# first to go (the unit tests run the same code on aarch64), as they stay out of the sanitizer
# net (scripts/sanitize.sh). The tests that skip themselves on aarch64 say why
# (kernel_isolation_test: an objdump check of the x86-64 AVX2 build).
declare -A X86_ONLY=(
  [fpga_synthesis_test]="hw/synth.sh and hw/pnr.sh run the build machine's yosys and nextpnr-ice40 (two minutes): the same runs as on x86"
)

started=$(date +%s)
elapsed() { echo "$(( $(date +%s) - started )) s"; }
fail_early() {  # fail_early MESSAGE: nothing to count
  echo "test_arm64: $1"
  echo "test_arm64: 0 skipped"
  echo "0 passed, 1 failed"
  exit 1
}

# ---- 1. packages ---------------------------------------------------------------------------
bash "$REPO/scripts/install_deps.sh"
CROSS_PACKAGES=(g++-aarch64-linux-gnu qemu-user mmdebstrap)
missing=()
for package in "${CROSS_PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done
if [[ ${#missing[@]} -gt 0 ]]; then
  SUDO=()
  if [[ "$(id -u)" -ne 0 ]]; then SUDO=(sudo -E); fi
  echo "test_arm64: installing ${missing[*]}"
  "${SUDO[@]}" apt-get update -q
  # --no-install-recommends: qemu-user recommends qemu-user-binfmt, which would register
  # qemu for foreign programs machine-wide; nothing here needs that.
  "${SUDO[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" </dev/null
fi

# ---- 2. sysroot ----------------------------------------------------------------------------
echo "== arm64: sysroot"
bash "$REPO/scripts/arm64_sysroot.sh" || fail_early "the arm64 sysroot could not be made"
SYSROOT="$(readlink -f "$OUT/sysroot")"
echo "test_arm64: sysroot ready ($(elapsed))"

# ---- 3. cross build ------------------------------------------------------------------------
echo "== arm64: build (workspace $WS)"
# A build configured against another sysroot (another package list) starts afresh: CMake's
# cache holds the sysroot's paths.
if [[ -f "$WS/sysroot" && "$(cat "$WS/sysroot")" != "$SYSROOT" ]]; then
  rm -rf "$WS/build" "$WS/devel"
fi
mkdir -p "$WS"
echo "$SYSROOT" > "$WS/sysroot"
if ! EMBEDDED_STEREO_WS="$WS" bash "$REPO/scripts/build.sh" \
     "-DCMAKE_TOOLCHAIN_FILE=$REPO/cmake/toolchain_aarch64.cmake" "-DEMBEDDED_STEREO_SYSROOT=$SYSROOT" \
     all tests </dev/null; then
  fail_early "the aarch64 build failed"
fi
echo "test_arm64: built ($(elapsed))"

rm -rf "$RESULTS" "$LOGS"
mkdir -p "$RESULTS" "$LOGS"
xml_escape() { sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g; s/"/\&quot;/g'; }

# ---- 4. the programs are aarch64 -----------------------------------------------------------
# Every ELF file the build left (programs, libraries, gtests), by its ELF header.
not_arm=""
elf_count=0
while IFS= read -r -d '' f; do
  if [[ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" == '177ELF' ]]; then
    elf_count=$((elf_count + 1))
    machine="$(readelf -h "$f" | sed -n 's/^ *Machine: *//p')"
    [[ "$machine" == "AArch64" ]] || not_arm+="$f: $machine"$'\n'
  fi
done < <(find "$WS/devel/lib" -type f -print0)
if [[ -n "$not_arm" || $elf_count -lt 10 ]]; then
  message="$elf_count ELF files, not all aarch64"
  echo "FAILED arm64 programs: $message"$'\n'"$not_arm"
  case="<testcase classname=\"arm64\" name=\"programs_are_aarch64\"><failure message=\"$message\">$(printf '%s' "$not_arm" | xml_escape)</failure></testcase>"
else
  echo "test_arm64: $elf_count programs and libraries in $WS/devel/lib, all aarch64 ELF"
  case="<testcase classname=\"arm64\" name=\"programs_are_aarch64\"/>"
fi
echo "<?xml version=\"1.0\"?><testsuite name=\"arm64\" tests=\"1\">$case</testsuite>" > "$RESULTS/arm64_programs.xml"

# ---- 5. the gtests under qemu --------------------------------------------------------------
mapfile -t TESTS < <(find "$REPO/test/core" "$REPO/test/backends" "$REPO/test/capture" "$REPO/test/ros" \
                       "$REPO/test/tools" -name '*_test.cpp' -printf '%f\n' | sed 's/\.cpp$//' | sort)
QEMU=(qemu-aarch64 -L "$SYSROOT")
ran=0
for t in "${TESTS[@]}"; do
  if [[ -n "${X86_ONLY[$t]:-}" ]]; then
    echo "--   $t: x86 only (${X86_ONLY[$t]})"
    continue
  fi
  xml="$RESULTS/$t.xml"
  t0=$(date +%s)
  status=0
  timeout --kill-after=30 "$TEST_TIMEOUT" "${QEMU[@]}" "$BIN/$t" --gtest_output="xml:$xml" \
    </dev/null > "$LOGS/$t.log" 2>&1 || status=$?
  ran=$((ran + 1))
  took=$(( $(date +%s) - t0 ))
  summary="$(grep -E '^\[  (PASSED|FAILED) |tests? ran' "$LOGS/$t.log" | tail -1 || true)"
  if [[ $status -eq 0 ]]; then
    echo "ok   $t ($took s) $summary"
  else
    echo "FAIL $t: exit status $status ($took s); log $LOGS/$t.log"
    tail -15 "$LOGS/$t.log" | sed 's/^/    /'
    # No result file (crash, time limit): one failed case stands for the binary.
    if [[ ! -s "$xml" ]] || ! grep -q "<testcase" "$xml"; then
      detail="$(tail -40 "$LOGS/$t.log" | xml_escape)"
      echo "<?xml version=\"1.0\"?><testsuite name=\"$t\" tests=\"1\" failures=\"1\"><testcase classname=\"arm64\" name=\"$t\"><failure message=\"exit status $status under qemu-aarch64 after $took s, no result file\">$detail</failure></testcase></testsuite>" > "$xml"
    fi
  fi
done
echo "test_arm64: ran ${ran} gtest binaries under qemu-aarch64 ($(elapsed) in all)"

# ---- 6. stereo_match: the same bytes as on x86-64 -------------------------------------------
# The aarch64 stereo_match under qemu and the native x86-64 one (the workspace scripts/test.sh
# builds; built here if missing) match the same pair (Debian's Aloe pair at half size, 640x552,
# written once as PNG so both read the same pixels) with every preset of config/ and with the FPGA
# backend's model device; each .pfm must be byte-identical (one case each).
NATIVE_WS="${EMBEDDED_STEREO_WS:-$REPO/.build_ws}"
NATIVE_MATCH="$NATIVE_WS/devel/lib/embedded_stereo/stereo_match"
PAIR="$OUT/same_bytes"
rm -rf "$PAIR"
mkdir -p "$PAIR"
if [[ ! -x "$NATIVE_MATCH" ]]; then
  echo "test_arm64: building the native stereo_match ($NATIVE_WS)"
  EMBEDDED_STEREO_WS="$NATIVE_WS" bash "$REPO/scripts/build.sh" stereo_match </dev/null > "$LOGS/native_build.log" 2>&1 || true
fi
/usr/bin/python3 - "$PAIR" <<'PYTHON' || true
import sys
import cv2
data = "/usr/share/doc/opencv-doc/examples/data/aloe"
for side in ("L", "R"):
    image = cv2.imread(data + side + ".jpg", cv2.IMREAD_COLOR)
    if image is not None:
        half = cv2.resize(image, None, fx=0.5, fy=0.5, interpolation=cv2.INTER_AREA)
        cv2.imwrite(f"{sys.argv[1]}/{side}.png", half[:552, :640])  # the FPGA's rows hold 640 pixels
PYTHON
same_cases=""
same_case() {  # same_case NAME ARGS...: one case, the two .pfm files compared byte by byte
  local name="$1" problem=""
  shift
  if [[ ! -x "$NATIVE_MATCH" ]]; then
    problem="no native stereo_match ($NATIVE_MATCH; see $LOGS/native_build.log)"
  elif [[ ! -f "$PAIR/L.png" ]]; then
    problem="no Aloe pair (opencv-doc's aloeL.jpg / aloeR.jpg)"
  elif ! "$NATIVE_MATCH" --left "$PAIR/L.png" --right "$PAIR/R.png" --output "$PAIR/$name.x86_64.pfm" "$@" \
         </dev/null > "$LOGS/same_$name.x86_64.log" 2>&1; then
    problem="x86-64 stereo_match failed: $(tail -2 "$LOGS/same_$name.x86_64.log" | tr '\n' ' ')"
  elif ! timeout 300 "${QEMU[@]}" "$BIN/stereo_match" --left "$PAIR/L.png" --right "$PAIR/R.png" \
         --output "$PAIR/$name.aarch64.pfm" "$@" </dev/null > "$LOGS/same_$name.aarch64.log" 2>&1; then
    problem="aarch64 stereo_match failed: $(tail -2 "$LOGS/same_$name.aarch64.log" | tr '\n' ' ')"
  elif ! cmp -s "$PAIR/$name.x86_64.pfm" "$PAIR/$name.aarch64.pfm"; then
    problem="the .pfm files differ: $(cmp "$PAIR/$name.x86_64.pfm" "$PAIR/$name.aarch64.pfm" 2>&1 | head -1)"
  fi
  if [[ -z "$problem" ]]; then
    echo "ok   stereo_match $name: x86-64 and aarch64 .pfm byte-identical ($(stat -c %s "$PAIR/$name.aarch64.pfm") bytes)"
    same_cases+="<testcase classname=\"arm64.same_bytes\" name=\"$name\"/>"
  else
    echo "FAILED arm64 stereo_match $name: $problem"
    same_cases+="<testcase classname=\"arm64.same_bytes\" name=\"$name\"><failure message=\"$(printf '%s' "$problem" | xml_escape)\"/></testcase>"
  fi
}
for config in "$REPO"/config/*.yaml; do
  preset="$(basename "$config" .yaml)"
  [[ "$preset" == affine_* ]] && continue  # an affine correction, not a matcher preset
  same_case "$preset" --config "$config"
done
same_case fpga_model --backend embedded_stereo/fpga --device model --fallback none
echo "<?xml version=\"1.0\"?><testsuite name=\"arm64.same_bytes\">$same_cases</testsuite>" > "$RESULTS/arm64_same_bytes.xml"
echo "test_arm64: stereo_match compared on both architectures ($(elapsed) in all)"

# ---- results -------------------------------------------------------------------------------
echo "== arm64: results ($RESULTS)"
/usr/bin/python3 "$REPO/scripts/count_results.py" "$RESULTS" --label arm64 --show-skipped --skipped-line test_arm64
