#!/usr/bin/env bash
# Places and routes the RTL core's datapath on a Lattice iCE40 HX8K with Debian's nextpnr-ice40
# and prints the Fmax its timing analysis gives: a measured figure for a fabric no faster than the
# Spartan-3E's (no open place and route exists for Xilinx parts).
#   hw/pnr.sh ice40 [OUT_DIR]      (OUT_DIR defaults to hw/build, which git ignores)
# What is placed: hw/pnr/datapath_timing.v, the core's pass and compact datapath (the device's
# lanes and largest window from hw/registers.yaml: sad_lane, selector_chain, right_view_tree,
# compact_checks without multipliers, as stereo_sad_core MULTIPLIERS 0 builds them), register to
# register. The whole core does not fit the HX8K's 7680 logic cells (its register file, band
# checks, sweeps and writers come on top): its packed size is printed beside, not placed.
# Prints, and writes to OUT_DIR/pnr_ice40.txt:
#   pnr: ice40 hx8k datapath fmax_mhz=F logic_cells=N/7680 lanes=L window=W target_mhz=50 PASS|FAIL
#   pnr: ice40 hx8k whole core logic_cells=N/7680 (packed, not placed)
# Exits 0 when the datapath routes at the device's logic clock (50 MHz) or more, 1 when it does
# not, 2 on a usage or tool error.
set -euo pipefail
export PATH=/usr/bin:$PATH
HW="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
family="${1:-}"
[ "$family" = ice40 ] || { echo "usage: hw/pnr.sh ice40 [OUT_DIR]" >&2; exit 2; }
out="${2:-$HW/build}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
for tool in yosys nextpnr-ice40; do
  command -v "$tool" >/dev/null || { echo "pnr.sh: no $tool (scripts/install_deps.sh installs it)" >&2; exit 2; }
done
/usr/bin/python3 "$HW/generate_interface.py" --spec "$HW/registers.yaml" --verilog "$out/fpga_interface.vh"
# the device's lanes and largest window; the target is its logic clock (timing.logic_clock_hz)
read -r lanes window target_mhz < <(/usr/bin/python3 -c "import sys, yaml; s = yaml.safe_load(open(sys.argv[1])); l = s['limits']; print(l['parallel_disparities'], l['max_window'], '%g' % (s['timing']['logic_clock_hz'] / 1e6))" "$HW/registers.yaml")
# the harness and the core's modules (yosys keeps those under the harness's top)
sources=("$HW/pnr/datapath_timing.v" "$HW"/rtl/*.v)
if ! yosys -q -l "$out/yosys_ice40_datapath.log" \
     -p "read_verilog -I$out ${sources[*]}; chparam -set LANES $lanes -set MAX_WINDOW $window datapath_timing; synth_ice40 -top datapath_timing -json $out/datapath_ice40.json" \
     >/dev/null; then
  echo "pnr.sh: yosys failed on the datapath, see $out/yosys_ice40_datapath.log" >&2
  exit 2
fi
# nextpnr's own seed (the default) makes the result the same run to run.
if ! nextpnr-ice40 --hx8k --package ct256 --json "$out/datapath_ice40.json" --freq "$target_mhz" \
     --asc "$out/datapath_ice40.asc" >"$out/nextpnr_ice40_datapath.log" 2>&1; then
  echo "pnr.sh: nextpnr-ice40 failed on the datapath, see $out/nextpnr_ice40_datapath.log" >&2
  exit 2
fi
# the last report is the one after routing
fmax="$(grep -o "Max frequency for clock '[^']*': [0-9.]* MHz" "$out/nextpnr_ice40_datapath.log" | tail -1 | grep -o '[0-9.]* MHz' | cut -d' ' -f1)"
cells="$(grep -o 'ICESTORM_LC: *[0-9]*/ *[0-9]*' "$out/nextpnr_ice40_datapath.log" | head -1 | tr -d ' ' | cut -d: -f2)"
[ -n "$fmax" ] && [ -n "$cells" ] || { echo "pnr.sh: no timing report in $out/nextpnr_ice40_datapath.log" >&2; exit 2; }
verdict="$(/usr/bin/python3 -c "import sys; print('PASS' if float(sys.argv[1]) >= float(sys.argv[2]) else 'FAIL')" "$fmax" "$target_mhz")"
line="pnr: ice40 hx8k datapath fmax_mhz=$fmax logic_cells=$cells lanes=$lanes window=$window target_mhz=$target_mhz $verdict"
# The whole core without multipliers, packed into logic cells (placing it fails: too many).
core_cells="?"
if yosys -q -l "$out/yosys_ice40_core.log" \
     -p "read_verilog -I$out $HW/rtl/*.v; chparam -set MULTIPLIERS 0 stereo_sad_core; synth_ice40 -top stereo_sad_core -json $out/core_ice40.json" \
     >/dev/null && nextpnr-ice40 --hx8k --package ct256 --json "$out/core_ice40.json" --pack-only \
     >"$out/nextpnr_ice40_core.log" 2>&1; then
  core_cells="$(grep -o 'ICESTORM_LC: *[0-9]*/ *[0-9]*' "$out/nextpnr_ice40_core.log" | head -1 | tr -d ' ' | cut -d: -f2)"
fi
printf '%s\npnr: ice40 hx8k whole core logic_cells=%s (packed, not placed)\n' "$line" "$core_cells" | tee "$out/pnr_ice40.txt"
[ "$verdict" = PASS ]
