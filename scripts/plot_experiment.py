#!/usr/bin/python3
"""The table and plot of a tracking experiment: scripts/cue_table.sh (cue
combinations) or scripts/prior_table.sh (motion priors).

Usage: plot_experiment.py KIND RUNS_TSV OUT_DIR
KIND is "cue" or "prior" (the labels of the configurations and the names of
the outputs). RUNS_TSV rows: sequence, config, particles, seed, run
directory (holding eval.json from `conetrack evaluate --json` and
seconds.txt). Writes OUT_DIR/results.json (every run), OUT_DIR/table.md
(per sequence, configuration and particle count: mean and standard deviation
over seeds of the root-relative MPJPE, the 2D error, and the failure rate:
the fraction of seeds whose track failed, root-relative MPJPE above 150 mm
for 10 consecutive frames; then, when the evaluations have them, the means
of the root-relative error's parts along and across the lines of sight,
rr_along_ray_mm and rr_across_ray_mm of `conetrack evaluate`, and of the
root-relative errors of the arms' joints (elbows and wrists) and of the
other joints, from its per_joint means: a lost arm shows there) and
OUT_DIR/<KIND>_table.png (MPJPE and failure rate against particles).
"""
import json
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {
    "cue": {
        "placeholder_edge": "placeholder edge",
        "learned_edge": "learned edge",
        "edge_ridge": "edge + ridge",
        "edge_ridge_flow": "edge + ridge + flow",
    },
    "prior": {
        "constant-velocity": "constant velocity",
        "walking": "PCA walking",
        "example": "example-based",
    },
}


ARM_JOINTS = ("left_elbow", "left_wrist", "right_elbow", "right_wrist")


def joint_group_means(evaluation):
    """The mean over the arms' joints (ARM_JOINTS) and over the other joints of
    the per-joint root-relative means, or (None, None) for an evaluation
    written before `conetrack evaluate` had per_joint."""
    per_joint = evaluation.get("per_joint")
    if not per_joint:
        return None, None
    means = {name: j["root_relative_mm"]["mean"] for name, j in per_joint.items()}
    arms = [means[n] for n in ARM_JOINTS]
    others = [m for n, m in means.items() if n not in ARM_JOINTS]
    return statistics.mean(arms), statistics.mean(others)


def read_runs(runs_tsv):
    runs = []
    with open(runs_tsv) as f:
        for line in f:
            seq, config, particles, seed, run = line.rstrip("\n").split("\t")
            with open(os.path.join(run, "eval.json")) as e:
                evaluation = json.load(e)
            metrics = evaluation["metrics"]
            failure = evaluation["failure"]
            seconds_path = os.path.join(run, "seconds.txt")
            seconds = float(open(seconds_path).read()) if os.path.exists(seconds_path) else None
            arms_rr, others_rr = joint_group_means(evaluation)
            runs.append({
                "sequence": seq, "config": config, "particles": int(particles), "seed": int(seed),
                "mpjpe_rr_mm": metrics["mpjpe_root_relative_mm"]["mean"],
                "mpjpe_mm": metrics["mpjpe_mm"]["mean"],
                "error_2d_px": metrics["error_2d_px"]["mean"],
                # Absent from evaluations written before conetrack had them.
                "rr_along_ray_mm": metrics.get("rr_along_ray_mm", {}).get("mean"),
                "rr_across_ray_mm": metrics.get("rr_across_ray_mm", {}).get("mean"),
                "arms_rr_mm": arms_rr, "other_joints_rr_mm": others_rr,
                "failed": 1.0 if failure["failed"] else 0.0,
                "failure_frame": failure["first_frame"],
                "seconds": seconds})
    return runs


def main():
    kind, runs_tsv, out = sys.argv[1], sys.argv[2], sys.argv[3]
    labels = LABELS[kind]
    runs = read_runs(runs_tsv)
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(runs, f, indent=1)

    sequences = list(dict.fromkeys(r["sequence"] for r in runs))
    configs = [c for c in labels if any(r["config"] == c for r in runs)]
    particle_counts = sorted({r["particles"] for r in runs})

    def cell(seq, config, p, key):
        values = [r[key] for r in runs
                  if r["sequence"] == seq and r["config"] == config and r["particles"] == p]
        if not values:
            return None, None, 0
        sd = statistics.stdev(values) if len(values) > 1 else 0.0
        return statistics.mean(values), sd, len(values)

    def rows(format_cell):
        """One table row per sequence and configuration, a cell per particle count:
        format_cell(seq, config, p), or dashes where no run has that count."""
        out_rows = []
        for seq in sequences:
            for config in configs:
                row = f"| {seq} | {labels[config]} |"
                for p in particle_counts:
                    row += format_cell(seq, config, p)
                out_rows.append(row)
        return out_rows

    def error_cells(seq, config, p):
        m, sd, n = cell(seq, config, p, "mpjpe_rr_mm")
        m2, sd2, _ = cell(seq, config, p, "error_2d_px")
        failed, _, _ = cell(seq, config, p, "failed")
        return (f" {m:.1f} ± {sd:.1f} | {m2:.1f} ± {sd2:.1f} | {round(failed * n)}/{n} |"
                if n else " – | – | – |")

    def pair_cells(first_key, second_key):
        def format_cell(seq, config, p):
            first, _, n = cell(seq, config, p, first_key)
            second, _, _ = cell(seq, config, p, second_key)
            return f" {first:.2f} / {second:.2f} |" if n else " – |"
        return format_cell

    def pair_table(title, first_key, second_key):
        if not all(r[first_key] is not None and r[second_key] is not None for r in runs):
            return []
        return (["", title, "", f"| sequence | {kind} |" + "".join(f" {p} |" for p in particle_counts),
                 "|---|---|" + "---|" * len(particle_counts)] +
                rows(pair_cells(first_key, second_key)))

    lines = []
    header = f"| sequence | {kind} |"
    rule = "|---|---|"
    for p in particle_counts:
        header += f" MPJPE-rr (mm), {p} | 2D (px), {p} | failed, {p} |"
        rule += "---|---|---|"
    lines += [header, rule] + rows(error_cells)
    seeds = sorted({r["seed"] for r in runs})
    lines.append("")
    lines.append(f"Mean ± standard deviation over seeds {', '.join(map(str, seeds))}; failed: "
                 "runs whose root-relative MPJPE exceeded 150 mm for 10 consecutive frames.")
    lines += pair_table("The root-relative error along / across the lines of sight (mm), means "
                        "over the seeds:", "rr_along_ray_mm", "rr_across_ray_mm")
    lines += pair_table("The root-relative error of the arms (elbows and wrists) / of the other "
                        "11 joints (mm), means over the seeds:", "arms_rr_mm", "other_joints_rr_mm")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    rows = 2 if kind == "prior" else 1
    fig, axes = plt.subplots(rows, len(sequences), figsize=(4.2 * len(sequences), 3.4 * rows),
                             squeeze=False)
    for column, seq in enumerate(sequences):
        for config in configs:
            xs, ms, sds, fails = [], [], [], []
            for p in particle_counts:
                m, sd, n = cell(seq, config, p, "mpjpe_rr_mm")
                if n:
                    xs.append(p)
                    ms.append(m)
                    sds.append(sd)
                    fails.append(cell(seq, config, p, "failed")[0])
            if not xs:
                continue
            axes[0][column].errorbar(xs, ms, yerr=sds, marker="o", capsize=3,
                                     label=labels[config])
            if rows == 2:
                axes[1][column].plot(xs, fails, marker="o", label=labels[config])
        for row in range(rows):
            ax = axes[row][column]
            ax.set_xscale("log")
            ax.set_xticks(particle_counts)
            ax.minorticks_off()  # the log axis would label 600, 700, ... too
            ax.set_xticklabels([str(p) for p in particle_counts])
            ax.set_xlabel("particles")
            ax.grid(True, alpha=0.3)
        axes[0][column].set_ylabel("root-relative MPJPE (mm)")
        axes[0][column].set_title(seq)
        if rows == 2:
            axes[1][column].set_ylabel("failure rate")
            axes[1][column].set_ylim(-0.05, 1.05)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"{kind}_table.png"), dpi=110)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
