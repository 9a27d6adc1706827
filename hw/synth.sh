#!/usr/bin/env bash
# Synthesizes the RTL SAD core (hw/rtl/, top stereo_sad_core) in the configuration of a part of
# hw/registers.yaml (its `parts`: the limits, and the part's lanes) with Debian's yosys and
# writes its resource table against the part:
#   xc3se  the Eyebot M6's Spartan-3E XC3S500E, 4 lanes (synth_xilinx -family xc3se:
#          experimental in yosys 0.23, but it maps LUT4s, carry chains, block RAMs and multipliers);
#   xc7    a small Artix-7 (XC7A35T), 16 lanes: the modern part.
#   hw/synth.sh xc3se|xc7 [OUT_DIR]      (OUT_DIR defaults to hw/build, which git ignores)
# Writes OUT_DIR/resources_FAMILY.md (and prints it), OUT_DIR/yosys_FAMILY.log and the mapped
# netlist. Exits 0 when the core fits the part, 1 when it does not, 2 on a usage or tool error.
# No open place-and-route exists for these parts: the table gives logic depth, not Fmax.
set -euo pipefail
export PATH=/usr/bin:$PATH
HW="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
family="${1:-}"
case "$family" in
  xc3se|xc7) ;;
  *) echo "usage: hw/synth.sh xc3se|xc7 [OUT_DIR]" >&2; exit 2 ;;
esac
out="${2:-$HW/build}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"
command -v yosys >/dev/null || { echo "synth.sh: no yosys (scripts/install_deps.sh installs it)" >&2; exit 2; }
# The core includes the Verilog interface generated from hw/registers.yaml.
/usr/bin/python3 "$HW/generate_interface.py" --spec "$HW/registers.yaml" --verilog "$out/fpga_interface.vh"
sources=("$HW"/rtl/*.v)
# The part's configuration (hw/registers.yaml's parts): its lanes by the LANES parameter.
lanes="$(/usr/bin/python3 -c "import sys, yaml; print([p['lanes'] for p in yaml.safe_load(open(sys.argv[1]))['parts'] if p['family'] == sys.argv[2]][0])" "$HW/registers.yaml" "$family")"
echo "synth.sh: $family with $lanes lanes"
if ! yosys -q -l "$out/yosys_$family.log" \
     -p "read_verilog -I$out ${sources[*]}; chparam -set LANES $lanes stereo_sad_core; synth_xilinx -family $family -top stereo_sad_core -flatten; write_json $out/netlist_$family.json" \
     >/dev/null; then
  echo "synth.sh: yosys failed, see $out/yosys_$family.log" >&2
  exit 2
fi
exec /usr/bin/python3 "$HW/resource_table.py" --family "$family" --netlist "$out/netlist_$family.json" \
  --out "$out/resources_$family.md"
