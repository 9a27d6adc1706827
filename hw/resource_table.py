#!/usr/bin/python3
"""The resource table of a yosys synthesis of the RTL core (hw/synth.sh): cells of the mapped
netlist against the part's resources, and the longest logic path between registers.

  resource_table.py --family xc3se|xc7 --netlist NETLIST.json --out TABLE.md

Exits 0 when the core fits the part, 1 when it does not. There is no open place-and-route for
Xilinx parts: slices are an estimate (two LUTs and two flip-flops a slice, a lower bound), and
the logic depth is counted in cells, not timed.
"""
import argparse
import collections
import json
import sys

# The parts: xc3se is the M6's Spartan-3E S3E500 (thesis Table 2-1); xc7 a small Artix-7
# (XC7A35T) for a modern part.
PARTS = {
    "xc3se": {"name": "Spartan-3E XC3S500E", "luts": 9312, "lut_inputs": 4, "ffs": 9312, "slices": 4656,
              "luts_per_slice": 2, "brams": 20, "bram_kbit": 18, "multipliers": 20},
    "xc7": {"name": "Artix-7 XC7A35T", "luts": 20800, "lut_inputs": 6, "ffs": 41600, "slices": 5200,
            "luts_per_slice": 4, "brams": 50, "bram_kbit": 36, "multipliers": 90},
}

SEQUENTIAL_PREFIXES = ("FD", "RAMB", "BUFG", "IBUF", "OBUF", "SRL", "DSP48", "MULT18X18S")


def kind(cell_type):
    if cell_type.startswith("LUT") or cell_type == "INV":
        return "lut"
    if cell_type.startswith("FD"):
        return "ff"
    if cell_type.startswith("RAMB36"):
        return "bram36"
    if cell_type.startswith("RAMB"):
        return "bram"
    if cell_type.startswith("RAM") and ("X1D" in cell_type or "X1S" in cell_type or cell_type.startswith("RAM3")):
        return "lutram"
    if cell_type.startswith("SRL"):
        return "srl"
    if cell_type.startswith("MULT") or cell_type.startswith("DSP"):
        return "multiplier"
    if cell_type.startswith("MUXF"):
        return "muxf"
    if cell_type in ("MUXCY", "XORCY", "CARRY4"):
        return "carry"
    return "other"


def lutram_luts(cell_type):
    # RAM16X1D / RAM32X1D / RAM64X1D: two LUTs (write and read ports); RAM16X1S: one.
    return 2 if "X1D" in cell_type else 1


def longest_path(cells):
    """Longest chain of LUTs (distributed-RAM reads included) between sequential cells or ports;
    wide-function muxes and carry cells are followed but not counted as levels (the muxes on the
    deepest path and the longest carry chain are reported apart)."""
    driver = {}
    for name, c in cells.items():
        for port, bits in c["connections"].items():
            if c["port_directions"].get(port) == "output":
                for b in bits:
                    if isinstance(b, int):
                        driver[b] = name
    weight = {}
    for name, c in cells.items():
        k = kind(c["type"])
        weight[name] = (1 if k in ("lut", "lutram") else 0, {"MUXCY": 1, "CARRY4": 4}.get(c["type"], 0),
                        1 if k == "muxf" else 0)
    inputs = collections.defaultdict(set)
    for name, c in cells.items():
        if c["type"].startswith(SEQUENTIAL_PREFIXES):
            continue  # paths end at its inputs
        for port, bits in c["connections"].items():
            if c["port_directions"].get(port) != "input":
                continue
            if kind(c["type"]) == "lutram" and port in ("D", "WE", "WCLK"):
                continue  # the write side is clocked
            for b in bits:
                if isinstance(b, int) and b in driver:
                    d = driver[b]
                    if not cells[d]["type"].startswith(SEQUENTIAL_PREFIXES):
                        inputs[name].add(d)
    depth, carry, muxes = {}, {}, {}
    sys.setrecursionlimit(1000000)
    order, state = [], {}
    for start in cells:
        if start in state:
            continue
        stack = [(start, iter(inputs[start]))]
        state[start] = 1
        while stack:
            node, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                stack.pop()
                state[node] = 2
                order.append(node)
            elif nxt not in state:
                state[nxt] = 1
                stack.append((nxt, iter(inputs[nxt])))
    came_from = {}
    for node in order:
        w, cw, mw = weight[node]
        best, came_from[node] = max(((depth[i], i) for i in inputs[node] if i in depth), default=(0, None))
        muxes[node] = (muxes[came_from[node]] if came_from[node] is not None else 0) + mw
        best_carry = max((carry[i] for i in inputs[node] if i in carry), default=0)
        depth[node] = best + w
        carry[node] = best_carry + cw if cw else 0
    end = max(depth, key=depth.get) if depth else None
    path = []
    while end is not None:
        path.append(end)
        end = came_from.get(end)
    return (max(depth.values(), default=0), muxes.get(path[0], 0) if path else 0, max(carry.values(), default=0),
            list(reversed(path)))


def signal_names(netnames, cell, direction):
    """Public signal names on a cell's inputs or outputs (the registers a path starts or ends at)."""
    names = set()
    for port, bits in cell["connections"].items():
        if cell["port_directions"].get(port) != direction:
            continue
        for b in bits:
            for n in netnames.get(b, []):
                names.add(n)
    return sorted(names)[:3]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--family", required=True, choices=sorted(PARTS))
    ap.add_argument("--netlist", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    part = PARTS[a.family]
    with open(a.netlist) as f:
        netlist = json.load(f)
    top = next(m for m in netlist["modules"].values() if m.get("attributes", {}).get("top"))
    cells = top["cells"]
    counts = collections.Counter(c["type"] for c in cells.values())
    luts = sum(n for t, n in counts.items() if kind(t) == "lut")
    lutram = sum(n * lutram_luts(t) for t, n in counts.items() if kind(t) == "lutram")
    srl = sum(n for t, n in counts.items() if kind(t) == "srl")
    ffs = sum(n for t, n in counts.items() if kind(t) == "ff")
    brams = sum(n for t, n in counts.items() if kind(t) == "bram") + 2 * sum(n for t, n in counts.items() if kind(t) == "bram36")
    if a.family == "xc7":
        brams = brams / 2.0  # counted in RAMB36 (a RAMB18 is half of one)
    multipliers = sum(n for t, n in counts.items() if kind(t) == "multiplier")
    all_luts = luts + lutram + srl
    slices = max(-(-all_luts // part["luts_per_slice"]), -(-ffs // part["luts_per_slice"]))
    levels, wide_muxes, carry_chain, path = longest_path(cells)
    netnames = collections.defaultdict(list)
    for name, net in top["netnames"].items():
        if not name.startswith("$") and not net.get("hide_name"):
            for b in net["bits"]:
                if isinstance(b, int):
                    netnames[b].append(name)
    starts = signal_names(netnames, cells[path[0]], "input") if path else []
    ends = signal_names(netnames, cells[path[-1]], "output") if path else []
    rows = [
        ("LUTs (logic, incl. inverters)", luts, None),
        ("LUTs as distributed RAM / shift registers", lutram + srl, None),
        (f"LUT{part['lut_inputs']}s, all", all_luts, part["luts"]),
        ("flip-flops", ffs, part["ffs"]),
        ("slices (estimate, a lower bound)", slices, part["slices"]),
        (f"block RAMs ({part['bram_kbit']} kbit)", brams, part["brams"]),
        ("multipliers", multipliers, part["multipliers"]),
    ]
    fits = all(used <= limit for _, used, limit in rows if limit is not None)
    out = [f"Resources of stereo_sad_core on the {part['name']} (yosys synth_xilinx -family {a.family}):", "",
           "| resource | used | the part has | share |", "| --- | --- | --- | --- |"]
    for name, used, limit in rows:
        shown = f"{used:g}" if isinstance(used, float) else str(used)
        out.append(f"| {name} | {shown} | {limit if limit is not None else ''} | "
                   f"{'' if limit is None else f'{100.0 * used / limit:.0f} %'} |")
    out += ["", f"Longest logic path between registers: {levels} levels of LUTs (a distributed-RAM read counts as "
            f"one), with {wide_muxes} wide-function muxes (MUXF5..8) on it; the longest carry chain on a path {carry_chain} "
            "bits; not timed (no place-and-route). It starts at " + (", ".join(starts) or "?") + " and ends at " + (", ".join(ends) or "?") + ".", "",
            f"Fits the {part['name']}: {'yes' if fits else 'NO'}.", "",
            "Cells: " + ", ".join(f"{t} {n}" for t, n in sorted(counts.items())) + "."]
    with open(a.out, "w") as f:
        f.write("\n".join(out) + "\n")
    print("\n".join(out))
    return 0 if fits else 1


if __name__ == "__main__":
    sys.exit(main())
