#!/usr/bin/python3
"""The cue-combination table and plot of scripts/cue_table.sh.

Usage: plot_cue_table.py RUNS_TSV OUT_DIR
RUNS_TSV rows: sequence, config, particles, seed, run directory (holding
eval.json from `conetrack evaluate --json` and seconds.txt). Writes
OUT_DIR/results.json (every run), OUT_DIR/table.md (mean and standard
deviation over seeds of the root-relative MPJPE and the 2D error, per
sequence, configuration and particle count) and OUT_DIR/cue_table.png.
"""
import json
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CONFIG_LABELS = {
    "placeholder_edge": "placeholder edge",
    "learned_edge": "learned edge",
    "edge_ridge": "edge + ridge",
    "edge_ridge_flow": "edge + ridge + flow",
}


def main():
    runs_tsv, out = sys.argv[1], sys.argv[2]
    runs = []
    with open(runs_tsv) as f:
        for line in f:
            seq, config, particles, seed, run = line.rstrip("\n").split("\t")
            with open(os.path.join(run, "eval.json")) as e:
                metrics = json.load(e)["metrics"]
            seconds_path = os.path.join(run, "seconds.txt")
            seconds = float(open(seconds_path).read()) if os.path.exists(seconds_path) else None
            runs.append({
                "sequence": seq, "config": config, "particles": int(particles), "seed": int(seed),
                "mpjpe_rr_mm": metrics["mpjpe_root_relative_mm"]["mean"],
                "mpjpe_mm": metrics["mpjpe_mm"]["mean"],
                "error_2d_px": metrics["error_2d_px"]["mean"],
                "seconds": seconds})
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(runs, f, indent=1)

    sequences = list(dict.fromkeys(r["sequence"] for r in runs))
    configs = [c for c in CONFIG_LABELS if any(r["config"] == c for r in runs)]
    particle_counts = sorted({r["particles"] for r in runs})

    def cell(seq, config, p, key):
        values = [r[key] for r in runs
                  if r["sequence"] == seq and r["config"] == config and r["particles"] == p]
        if not values:
            return None, None, 0
        sd = statistics.stdev(values) if len(values) > 1 else 0.0
        return statistics.mean(values), sd, len(values)

    lines = []
    header = "| sequence | likelihood |"
    rule = "|---|---|"
    for p in particle_counts:
        header += f" MPJPE-rr (mm), {p} | 2D (px), {p} |"
        rule += "---|---|"
    lines += [header, rule]
    for seq in sequences:
        for config in configs:
            row = f"| {seq} | {CONFIG_LABELS[config]} |"
            for p in particle_counts:
                m, sd, n = cell(seq, config, p, "mpjpe_rr_mm")
                m2, sd2, _ = cell(seq, config, p, "error_2d_px")
                row += f" {m:.1f} ± {sd:.1f} | {m2:.1f} ± {sd2:.1f} |" if n else " – | – |"
            lines.append(row)
    seeds = sorted({r["seed"] for r in runs})
    lines.append("")
    lines.append(f"Mean ± standard deviation over seeds {', '.join(map(str, seeds))}.")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    fig, axes = plt.subplots(1, len(sequences), figsize=(4.2 * len(sequences), 3.6), squeeze=False)
    for ax, seq in zip(axes[0], sequences):
        for config in configs:
            xs, ms, sds = [], [], []
            for p in particle_counts:
                m, sd, n = cell(seq, config, p, "mpjpe_rr_mm")
                if n:
                    xs.append(p)
                    ms.append(m)
                    sds.append(sd)
            if not xs:
                continue
            ax.errorbar(xs, ms, yerr=sds, marker="o", capsize=3,
                        label=CONFIG_LABELS[config])
        ax.set_xscale("log")
        ax.set_xticks(particle_counts)
        ax.set_xticklabels([str(p) for p in particle_counts])
        ax.set_xlabel("particles")
        ax.set_ylabel("root-relative MPJPE (mm)")
        ax.set_title(seq)
        ax.grid(True, alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "cue_table.png"), dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
