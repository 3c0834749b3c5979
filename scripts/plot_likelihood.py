#!/usr/bin/env python3
"""Plot a learned likelihood model (conetrack train-likelihood).

Usage: plot_likelihood.py MODEL.h5 OUTDIR

For each cue (edge, ridge, flow) writes OUTDIR/<cue>.png: one column per
scale, on top p_on and p_off (densities, log y) against the response, below
the log ratio log p_on - log p_off, as in Sidenbladh & Black, "Learning the
statistics of people in images and video" (IJCV 2003), Figs. 5, 7 and 9.
Reads the layout of include/conetrack/io/likelihood_model_io.h. Prints each
written file on its own line.
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RESPONSE_LABEL = {
    "edge": "|f_e| (edge response)",
    "ridge": "f_r (ridge response)",
    "flow": "temporal difference (grey levels)",
}
SCALE_LABEL = {"edge": "sigma = {:g} px", "ridge": "sigma = {:g} px", "flow": "level {:g}"}


def read_model(path):
    cues = {}
    with h5py.File(path, "r") as f:
        fmt = f.attrs.get("format")
        if isinstance(fmt, bytes):
            fmt = fmt.decode()
        if fmt != "conetrack.likelihood":
            raise ValueError(f"{path}: not a conetrack likelihood model (format {fmt!r})")
        for cue in f:
            if not isinstance(f[cue], h5py.Group):
                continue
            for key in f[cue]:
                g = f[cue][key]
                h = {name: np.asarray(g[name][()], dtype=float)
                     for name in ("bin_edges", "p_on", "p_off", "log_ratio")}
                h["scale"] = float(g.attrs["scale"])
                h["num_on"] = int(g.attrs.get("num_on", 0))
                h["num_off"] = int(g.attrs.get("num_off", 0))
                cues.setdefault(cue, []).append(h)
    for hs in cues.values():
        hs.sort(key=lambda h: h["scale"])
    return cues


def plot_cue(cue, histograms, png):
    n = len(histograms)
    fig, axes = plt.subplots(2, n, figsize=(4.2 * n, 6.4), squeeze=False,
                             gridspec_kw={"height_ratios": [2, 1]}, sharex="col")
    for i, h in enumerate(histograms):
        edges = h["bin_edges"]
        centres = 0.5 * (edges[:-1] + edges[1:])
        top, bottom = axes[0][i], axes[1][i]
        top.semilogy(centres, h["p_on"], "-", color="tab:red", label=f"p_on ({h['num_on']})")
        top.semilogy(centres, h["p_off"], "--", color="tab:blue", label=f"p_off ({h['num_off']})")
        top.set_title(f"{cue}, " + SCALE_LABEL.get(cue, "scale {:g}").format(h["scale"]))
        top.legend(fontsize=8)
        top.grid(True, which="both", alpha=0.3)
        if i == 0:
            top.set_ylabel("density")
        bottom.plot(centres, h["log_ratio"], "-", color="black")
        bottom.axhline(0.0, color="grey", linewidth=0.8)
        bottom.grid(True, alpha=0.3)
        bottom.set_xlabel(RESPONSE_LABEL.get(cue, "response"))
        if i == 0:
            bottom.set_ylabel("log p_on / p_off")
        if cue != "edge":
            # Symmetric responses: the bulk is near 0, show the central range.
            lim = max(abs(edges[0]), abs(edges[-1]))
            bottom.set_xlim(-lim, lim)
    fig.suptitle(f"Learned {cue} likelihood (Sidenbladh & Black 2003)")
    fig.tight_layout()
    fig.savefig(png, dpi=90)
    plt.close(fig)


def main(argv):
    if len(argv) != 3:
        print("usage: plot_likelihood.py MODEL.h5 OUTDIR", file=sys.stderr)
        return 2
    model, outdir = argv[1], argv[2]
    try:
        cues = read_model(model)
    except (OSError, KeyError, ValueError) as e:
        print(f"{model}: cannot read the model: {e}", file=sys.stderr)
        return 1
    if not cues:
        print(f"{model}: the model has no histograms", file=sys.stderr)
        return 1
    os.makedirs(outdir, exist_ok=True)
    for cue in sorted(cues):
        png = os.path.join(outdir, f"{cue}.png")
        plot_cue(cue, cues[cue], png)
        print(png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
