#!/usr/bin/env python3
"""Plots of an `evaluate` output folder (run with Debian's /usr/bin/python3 + python3-matplotlib).

Reads window_sweep.csv, error_profile.csv, sparsification.csv and metrics.csv from DIR and
writes DIR/plots/: window_size.png (thesis Figure 5-3), error_vs_min_sad.png (Figures
6-8 / 6-10), sparsification.png and bad_pixels.png.

usage: plot_evaluation.py DIR
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def window_size(rows, out):
    rows = [r for r in rows if r["region"] == "known"]
    if not rows:
        return
    scenes = sorted({r["scene"] for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for s in scenes:
        rs = sorted((r for r in rows if r["scene"] == s), key=lambda r: int(r["window_size"]))
        w = [int(r["window_size"]) for r in rs]
        total = [int(r["pixels"]) for r in rs]
        axes[0].plot(w, [int(r["thesis_count"]) / t * 100 for r, t in zip(rs, total)], "o-", label=s)
        axes[1].plot(w, [float(r["mean_abs_error"]) for r in rs], "o-", label=s)
    axes[0].set_ylabel("pixels with |error| >= 1 px, % of known gt")
    axes[1].set_ylabel("mean |error|, px")
    for a in axes:
        a.set_xlabel("SAD window side, px")
        a.grid(True, alpha=0.3)
        a.legend()
    fig.suptitle("Plain SAD error against window size (thesis Figure 5-3)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "window_size.png"), dpi=100)
    plt.close(fig)


def error_profile(rows, out):
    if not rows:
        return
    groups = defaultdict(list)
    for r in rows:
        groups[(r["scene"], r["configuration"])].append(r)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for (scene, config), rs in sorted(groups.items()):
        x = [0.5 * (float(r["cost_low"]) + float(r["cost_high"])) for r in rs]
        ax.plot(x, [float(r["mean_abs_error"]) for r in rs], ".-", label=f"{scene} {config}")
    ax.set_xscale("symlog", linthresh=1.0)
    ax.set_xlabel("minimum SAD per window pixel (grey levels); x 49 = thesis units for 7x7")
    ax.set_ylabel("mean |error|, px (equal-count bins)")
    ax.set_title("Mean error against the minimum SAD (thesis Figures 6-8 / 6-10)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "error_vs_min_sad.png"), dpi=100)
    plt.close(fig)


def sparsification(rows, out):
    if not rows:
        return
    groups = defaultdict(list)
    for r in rows:
        groups[(r["scene"], r["configuration"], r["score"])].append(r)
    scenes = sorted({k[0] for k in groups})
    fig, axes = plt.subplots(1, len(scenes), figsize=(5.5 * len(scenes), 4.5), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        for (s, config, score), rs in sorted(groups.items()):
            if s != scene or (score != "output" and config != "sad7_plain"):
                continue
            label = f"{config}" if score == "output" else f"{config} by {score}"
            ax.plot([float(r["density"]) for r in rs], [100 * float(r["error_rate"]) for r in rs],
                    "-", label=f"{label} (AUC {float(rs[0]['area']):.3f})")
        ax.set_title(f"{scene}: sparsification (nonocc, > 1 px)")
        ax.set_xlabel("density (kept / evaluated)")
        ax.set_ylabel("bad pixels among kept, %")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "sparsification.png"), dpi=100)
    plt.close(fig)


def bad_pixels(rows, out):
    rows = [r for r in rows if r["region"] == "nonocc"]
    if not rows:
        return
    scenes = sorted({r["scene"] for r in rows})
    configs = list(dict.fromkeys(r["configuration"] for r in rows))
    fig, ax = plt.subplots(figsize=(max(6, 1.6 * len(scenes) * len(configs) / 3), 4.5))
    width = 0.8 / len(configs)
    for i, c in enumerate(configs):
        values = []
        for s in scenes:
            match = [r for r in rows if r["scene"] == s and r["configuration"] == c]
            values.append(100 * float(match[0]["bad_1"]) if match else 0)
        ax.bar([j + i * width for j in range(len(scenes))], values, width, label=c)
    ax.set_xticks([j + 0.4 - width / 2 for j in range(len(scenes))])
    ax.set_xticklabels(scenes)
    ax.set_ylabel("bad > 1 px, nonocc, missing = bad (%)")
    ax.set_title("Middlebury v2 bad-pixel rate")
    ax.legend(fontsize=7)
    ax.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "bad_pixels.png"), dpi=100)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    out = os.path.join(folder, "plots")
    os.makedirs(out, exist_ok=True)
    window_size(read(os.path.join(folder, "window_sweep.csv")), out)
    error_profile(read(os.path.join(folder, "error_profile.csv")), out)
    sparsification(read(os.path.join(folder, "sparsification.csv")), out)
    bad_pixels(read(os.path.join(folder, "metrics.csv")), out)


if __name__ == "__main__":
    main()
