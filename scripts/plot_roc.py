#!/usr/bin/env python3
"""Plot the ROC curve of `conetrack evaluate-failure`.

Usage: /usr/bin/python3 scripts/plot_roc.py EVALUATION.json OUT.png

EVALUATION.json is evaluate-failure's summary: "roc" (a list of
[false-positive rate, true-positive rate] points), "auc", "samples", "lost",
"at_threshold" (the operating point: "threshold", "recall",
"false_positive_rate") and "recorded_verdicts" (the runs' own k-of-n
verdicts, likewise). The figure shows the curve, chance, and both points.
Exits 1 with a one-line message on bad input or when matplotlib is missing.
"""
import json
import sys


def fail(message):
    print(f"plot_roc.py: error: {message}", file=sys.stderr)
    sys.exit(1)


def main(argv):
    if len(argv) != 3:
        fail("usage: plot_roc.py EVALUATION.json OUT.png")
    try:
        with open(argv[1]) as f:
            e = json.load(f)
        roc = [(float(x), float(y)) for x, y in e["roc"] if x is not None and y is not None]
        auc, op, rec = e["auc"], e["at_threshold"], e["recorded_verdicts"]
    except OSError as err:
        fail(f"{argv[1]}: {err.strerror}")
    except (ValueError, KeyError, TypeError) as err:
        fail(f"{argv[1]}: not an evaluate-failure summary ({err})")
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        fail(f"matplotlib is not available to {sys.executable} "
             "(Debian: apt-get install python3-matplotlib)")
    fig, ax = plt.subplots(figsize=(5.5, 5), constrained_layout=True)
    auc_text = "n/a (one class only)" if auc is None else f"{auc:.3f}"
    ax.plot([p[0] for p in roc], [p[1] for p in roc], color="tab:blue",
            label=f"P(lost) of the model, AUC {auc_text}")
    ax.plot([0, 1], [0, 1], color="grey", linestyle=":", label="chance")
    for point, style, name in ((op, "o", f"P(lost) > {op['threshold']:g}"),
                               (rec, "s", "the runs' k-of-n verdicts")):
        if point["recall"] is not None and point["false_positive_rate"] is not None:
            ax.plot(point["false_positive_rate"], point["recall"], style, label=name)
    ax.set_xlabel("false-positive rate (good chain frames called lost)")
    ax.set_ylabel("true-positive rate (lost chain frames found)")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right")
    ax.set_title(f"failure detector: {e['samples']} chain frames, {e['lost']} lost")
    try:
        fig.savefig(argv[2], dpi=100)
    except OSError as err:
        fail(f"{argv[2]}: {err.strerror}")


if __name__ == "__main__":
    main(sys.argv)
