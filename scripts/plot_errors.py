#!/usr/bin/env python3
"""Plot the per-frame errors of `conetrack evaluate` against the frame index.

Usage: /usr/bin/python3 scripts/plot_errors.py ERRORS.csv OUT.png

ERRORS.csv has the columns written by `conetrack evaluate`:
  frame_index,mpjpe_mm,mpjpe_root_relative_mm,error_2d_px,pck3d,pck2d,
  rr_along_ray_mm,rr_across_ray_mm,root_depth_mm
(the last three are optional: older files lack them). The figure has panels
sharing the frame axis: the 3D MPJPE (mm), absolute (world frame) and
root-relative, with the latter's parts along and across the lines of sight
when the file has them; the root's signed depth error along its line of
sight (mm, + = farther than the truth) when the file has it; and the 2D
joint error (px). Undefined
values ("nan") leave gaps. Exits 1 with a one-line message on bad input or
when matplotlib is missing.
"""
import csv
import math
import os
import sys


def fail(message):
    print(f"plot_errors.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def read_columns(path):
    wanted = ["frame_index", "mpjpe_mm", "mpjpe_root_relative_mm", "error_2d_px"]
    optional = ["rr_along_ray_mm", "rr_across_ray_mm", "root_depth_mm"]
    try:
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            missing = [c for c in wanted if c not in (reader.fieldnames or [])]
            if missing:
                fail(f"{path}: missing column(s) {', '.join(missing)}")
            wanted += [c for c in optional if c in reader.fieldnames]
            columns = {c: [] for c in wanted}
            for line, row in enumerate(reader, start=2):
                try:
                    for c in wanted:
                        columns[c].append(float(row[c]))
                except (TypeError, ValueError):
                    fail(f"{path}:{line}: not a number")
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    return columns


def main(argv):
    if len(argv) != 3:
        fail("usage: plot_errors.py ERRORS.csv OUT.png")
    csv_path, png_path = argv[1], argv[2]
    columns = read_columns(csv_path)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail(f"matplotlib is not available to {sys.executable} "
             "(Debian: apt-get install python3-matplotlib)")

    frames = columns["frame_index"]
    depth = "root_depth_mm" in columns
    fig, axes = plt.subplots(3 if depth else 2, 1, sharex=True, figsize=(9, 8 if depth else 6),
                             constrained_layout=True)
    ax3d, ax2d = axes[0], axes[-1]
    ax3d.plot(frames, columns["mpjpe_mm"], label="MPJPE (world frame)", color="tab:blue")
    ax3d.plot(frames, columns["mpjpe_root_relative_mm"], label="MPJPE root-relative",
              color="tab:orange")
    if "rr_along_ray_mm" in columns and "rr_across_ray_mm" in columns:
        ax3d.plot(frames, columns["rr_along_ray_mm"], label="root-relative, along the rays",
                  color="tab:orange", linestyle="--", linewidth=1)
        ax3d.plot(frames, columns["rr_across_ray_mm"], label="root-relative, across the rays",
                  color="tab:orange", linestyle=":", linewidth=1)
    ax3d.set_ylabel("3D error (mm)")
    ax3d.set_ylim(bottom=0)
    ax3d.legend(loc="upper left")
    ax3d.grid(True, alpha=0.3)
    if depth:
        axes[1].plot(frames, columns["root_depth_mm"], label="root depth error (+ = farther)",
                     color="tab:purple")
        axes[1].axhline(0, color="black", linewidth=0.8)
        axes[1].set_ylabel("along the line of sight (mm)")
        axes[1].legend(loc="upper left")
        axes[1].grid(True, alpha=0.3)
    ax2d.plot(frames, columns["error_2d_px"], label="mean 2D joint error", color="tab:green")
    ax2d.set_ylabel("2D error (px)")
    ax2d.set_xlabel("frame index")
    ax2d.set_ylim(bottom=0)
    ax2d.legend(loc="upper left")
    ax2d.grid(True, alpha=0.3)
    finite = [x for x in columns["mpjpe_mm"] if not math.isnan(x)]
    mean = sum(finite) / len(finite) if finite else float("nan")
    ax3d.set_title(f"{os.path.basename(csv_path)}: {len(frames)} frames, mean MPJPE {mean:.1f} mm")
    try:
        fig.savefig(png_path, dpi=100)
    except OSError as e:
        fail(f"{png_path}: {e.strerror}")


if __name__ == "__main__":
    main(sys.argv)
