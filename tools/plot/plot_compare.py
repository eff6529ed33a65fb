#!/usr/bin/env python3
"""One comparison figure of NITSMC against BSC: quv-sim compare runs this on its output folder.

usage: plot_compare.py DIR   (reads DIR/nitsmc/ and DIR/bsc/, writes DIR/comparison.png)
"""
import sys

from quv_plot_common import COLORS, DESIRED, plt, read_csv, read_json, save


def main(folder):
    runs = {k: read_csv(f"{folder}/{k}/trajectory.csv") for k in ("nitsmc", "bsc")}
    scenario = read_json(f"{folder}/nitsmc/summary.json")["scenario"]
    axes_names = ["zeta"] if scenario == "depth" else ["xi", "eta", "zeta"]
    symbols = {"xi": "ξ", "eta": "η", "zeta": "ζ"}
    fig, axes = plt.subplots(len(axes_names) + 1, 1, figsize=(8, 2.3 * (len(axes_names) + 1)), sharex=True)
    for ax, axis in zip(axes, axes_names):
        for k, c in runs.items():
            ax.plot(c["t"], [a - d for a, d in zip(c[axis], c[axis + "_d"])], label=k.upper(), color=COLORS[k],
                    linewidth=0.9)
        ax.set_ylabel(symbols[axis] + "_e [m]")
        ax.grid(True)
        ax.legend(loc="upper right")
    ax = axes[-1]
    c0 = runs["nitsmc"]
    ax.plot(c0["t"], c0["theta_d"], label="θ_d", **DESIRED)
    for k, c in runs.items():
        ax.plot(c["t"], c["theta"], label="θ " + k.upper(), color=COLORS[k], linewidth=0.9)
    ax.set_ylabel("θ [rad]")
    ax.grid(True)
    ax.legend(loc="upper right")
    axes[0].set_title(f"{scenario}: NITSMC against BSC")
    axes[-1].set_xlabel("t [s]")
    if scenario == "depth":
        for a in axes:
            a.set_xlim(0, min(25, c0["t"][-1]))
    save(fig, folder, "comparison.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
