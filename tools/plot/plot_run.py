#!/usr/bin/env python3
"""Plots of one run, like the paper's figures 3-12: quv-sim runs this on its output folder.

usage: plot_run.py DIR   (reads DIR/trajectory.csv and DIR/summary.json, writes DIR/*.png)
"""
import sys

from quv_plot_common import DESIRED, plt, read_csv, read_json, save


def error(c, axis):
    return [a - d for a, d in zip(c[axis], c[axis + "_d"])]


def plot_depth(c, title, folder):
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(c["t"], c["zeta_d"], label="ζ_d", **DESIRED)
    ax.plot(c["t"], c["zeta"], label="ζ", color="tab:blue")
    ax.set(xlim=(0, min(25, c["t"][-1])), xlabel="t [s]", ylabel="ζ [m]", title=title + ": depth tracking (fig. 3)")
    ax.legend()
    ax.grid(True)
    save(fig, folder, "depth.png")
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.plot(c["t"], error(c, "zeta"), color="tab:blue")
    ax.set(xlim=(0, min(25, c["t"][-1])), xlabel="t [s]", ylabel="ζ - ζ_d [m]", title=title + ": depth error (fig. 4)")
    ax.grid(True)
    save(fig, folder, "depth_error.png")


def plot_3d(c, title, folder):
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(c["xi_d"], c["eta_d"], c["zeta_d"], label="desired", **DESIRED)
    ax.plot(c["xi"], c["eta"], c["zeta"], label="actual", color="tab:blue")
    ax.set(xlabel="ξ [m]", ylabel="η [m]", zlabel="ζ [m]", title=title + ": 3D trajectory")
    ax.legend()
    save(fig, folder, "trajectory_3d.png")


def stacked(c, title, folder, name, subtitle, panels, height=7.0):
    """One figure of panels over a shared time axis; each panel is (ylabel, [(series, kind)])
    with kind "desired", "actual" or "input"."""
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, height), sharex=True)
    styles = {"desired": DESIRED, "actual": dict(color="tab:blue"), "input": dict(color="tab:green", linewidth=0.8)}
    for ax, (ylabel, lines) in zip(axes, panels):
        for label, values, kind in lines:
            ax.plot(c["t"], values, label=label, **styles[kind])
        if len(lines) > 1:
            ax.legend(loc="upper right")
        ax.set_ylabel(ylabel)
        ax.grid(True)
    axes[0].set_title(f"{title}: {subtitle}")
    axes[-1].set_xlabel("t [s]")
    save(fig, folder, name)


AXES = [("xi", "ξ"), ("eta", "η"), ("zeta", "ζ")]
ANGLES = [("phi", "φ"), ("theta", "θ")]


def plot_positions(c, title, folder):
    panels = [(sym + " [m]", [(sym + "_d", c[k + "_d"], "desired"), (sym, c[k], "actual")]) for k, sym in AXES]
    stacked(c, title, folder, "position.png", "position against desired", panels)


def plot_errors(c, title, folder):
    panels = [(sym + "_e [m]", [(None, error(c, k), "actual")]) for k, sym in AXES]
    stacked(c, title, folder, "errors.png", "tracking error (actual - desired)", panels)


def plot_attitude(c, title, folder):
    panels = [(sym + " [rad]", [(sym + "_d", c[k + "_d"], "desired"), (sym, c[k], "actual")]) for k, sym in ANGLES]
    stacked(c, title, folder, "attitude.png", "attitude against desired", panels, height=5.5)


def plot_inputs(c, title, folder):
    panels = [(f"{n} [{u}]", [(None, c[n], "input")]) for n, u in [("U1", "N"), ("U2", "N m"), ("U3", "N m")]]
    stacked(c, title, folder, "inputs.png", "control inputs", panels)


def main(folder):
    c = read_csv(folder + "/trajectory.csv")
    s = read_json(folder + "/summary.json")
    title = f"{s['scenario']} / {s['controller'].upper()}"
    if s["scenario"] == "depth":
        plot_depth(c, title, folder)
    else:
        plot_3d(c, title, folder)
        plot_positions(c, title, folder)
        plot_errors(c, title, folder)
        plot_attitude(c, title, folder)
    plot_inputs(c, title, folder)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
