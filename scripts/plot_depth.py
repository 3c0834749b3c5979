#!/usr/bin/env python3
"""Plot the root's depth error over the frames, runs grouped by panel and mode.

Usage: /usr/bin/python3 scripts/plot_depth.py OUT.png PANEL:MODE:ERRORS.csv ...

Each argument names a panel (e.g. "walk, shipped settings"), a mode (e.g.
"ground on") and the per-frame errors CSV of `conetrack evaluate` (its
root_depth_mm column: the root's signed error along its line of sight, mm,
+ = farther than the truth). One panel per distinct PANEL, one colour per
MODE, one line per CSV (a seed), with the +-100 mm band of the depth issue.
Exits 1 with a one-line message on bad input or when matplotlib is missing.
"""
import csv
import math
import sys


def fail(message):
    print(f"plot_depth.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def read_depth(path):
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            if "root_depth_mm" not in (reader.fieldnames or []):
                fail(f"{path}: no root_depth_mm column (an errors CSV of conetrack evaluate)")
            frames, depth = [], []
            for line, row in enumerate(reader, start=2):
                try:
                    frames.append(int(row["frame_index"]))
                    depth.append(float(row["root_depth_mm"]))
                except (TypeError, ValueError):
                    fail(f"{path}:{line}: not a number")
            return frames, depth
    except OSError as e:
        fail(f"{path}: {e.strerror}")


def main(argv):
    if len(argv) < 3:
        fail("usage: plot_depth.py OUT.png PANEL:MODE:ERRORS.csv ...")
    runs = []
    for arg in argv[2:]:
        parts = arg.split(":", 2)
        if len(parts) != 3:
            fail(f"'{arg}' is not PANEL:MODE:ERRORS.csv")
        runs.append((parts[0], parts[1], *read_depth(parts[2])))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail(f"matplotlib is not available to {sys.executable} "
             "(Debian: apt-get install python3-matplotlib)")
    panels = list(dict.fromkeys(r[0] for r in runs))
    modes = list(dict.fromkeys(r[1] for r in runs))
    colours = {m: c for m, c in zip(modes, ["tab:red", "tab:blue", "tab:green", "tab:purple"])}
    cols = 3 if len(panels) % 3 == 0 else (2 if len(panels) > 1 else 1)
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(6 * cols, 3.6 * rows), squeeze=False,
                             constrained_layout=True)
    for k, panel in enumerate(panels):
        ax = axes[k // cols][k % cols]
        seen = set()
        for p, mode, frames, depth in runs:
            if p != panel:
                continue
            ax.plot(frames, depth, color=colours.get(mode, "black"), linewidth=1.2, alpha=0.8,
                    label=None if mode in seen else mode)
            seen.add(mode)
        ax.axhspan(-100, 100, color="grey", alpha=0.12, label="within 100 mm")
        ax.axhline(0, color="black", linewidth=0.8)
        ax.set_title(panel)
        ax.set_xlabel("frame index")
        ax.set_ylabel("root depth error (mm, + = farther)")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    for k in range(len(panels), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    try:
        fig.savefig(argv[1], dpi=100)
    except OSError as e:
        fail(f"{argv[1]}: {e.strerror}")


if __name__ == "__main__":
    main(sys.argv)
