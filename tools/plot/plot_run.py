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


def plot_positions(c, title, folder):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, axis, sym in zip(axes, ["xi", "eta", "zeta"], ["ξ", "η", "ζ"]):
        ax.plot(c["t"], c[axis + "_d"], label=sym + "_d", **DESIRED)
        ax.plot(c["t"], c[axis], label=sym, color="tab:blue")
        ax.set_ylabel(sym + " [m]")
        ax.legend(loc="upper right")
        ax.grid(True)
    axes[0].set_title(title + ": position against desired")
    axes[-1].set_xlabel("t [s]")
    save(fig, folder, "position.png")


def plot_errors(c, title, folder):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, axis, sym in zip(axes, ["xi", "eta", "zeta"], ["ξ", "η", "ζ"]):
        ax.plot(c["t"], error(c, axis), color="tab:blue")
        ax.set_ylabel(sym + "_e [m]")
        ax.grid(True)
    axes[0].set_title(title + ": tracking error (actual - desired)")
    axes[-1].set_xlabel("t [s]")
    save(fig, folder, "errors.png")


def plot_attitude(c, title, folder):
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for ax, ang, sym in zip(axes, ["phi", "theta"], ["φ", "θ"]):
        ax.plot(c["t"], c[ang + "_d"], label=sym + "_d", **DESIRED)
        ax.plot(c["t"], c[ang], label=sym, color="tab:blue")
        ax.set_ylabel(sym + " [rad]")
        ax.legend(loc="upper right")
        ax.grid(True)
    axes[0].set_title(title + ": attitude against desired")
    axes[-1].set_xlabel("t [s]")
    save(fig, folder, "attitude.png")


def plot_inputs(c, title, folder):
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    for ax, name, unit in zip(axes, ["U1", "U2", "U3"], ["N", "N m", "N m"]):
        ax.plot(c["t"], c[name], color="tab:green", linewidth=0.8)
        ax.set_ylabel(f"{name} [{unit}]")
        ax.grid(True)
    axes[0].set_title(title + ": control inputs")
    axes[-1].set_xlabel("t [s]")
    save(fig, folder, "inputs.png")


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
