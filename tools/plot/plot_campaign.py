#!/usr/bin/env python3
"""The error distributions of a robustness campaign: quv-sim campaign (and campaign-merge) run
this on its output folder.

usage: plot_campaign.py DIR   (reads DIR/campaign.json, writes DIR/campaign_errors.png)

Top: per axis, each controller's max |error| over the runs (box: quartiles, whiskers: 5th and
95th percentiles, dots: the rest). Bottom: the worst axis against the two conditions that move it
most (the current's speed, the navigation delay), and NITSMC against BSC run by run (paired).
A lost run, with no error to show, is drawn at the top of its panel.
"""
import math
import sys

from quv_plot_common import COLORS, plt, read_json, save

AXES = [("xi", "ξ"), ("eta", "η"), ("zeta", "ζ")]
CONTROLLERS = ("nitsmc", "bsc")


def error(run, controller, axis=None):
    """The max |error| of one axis, or of the worst axis; inf when the run has none (lost early)."""
    e = run[controller]["max_abs_error_after_steady_m"]
    values = [e[axis]] if axis else [e[a] for a, _ in AXES]
    return max(math.inf if v is None else v for v in values)


def finite_or(values, top):
    return [v if math.isfinite(v) else top for v in values]


def main(folder):
    doc = read_json(f"{folder}/campaign.json")
    runs, settings = doc["runs"], doc["settings"]
    fig, axes = plt.subplots(2, 3, figsize=(13, 8))
    for ax, (axis, symbol) in zip(axes[0], AXES):
        data = [[error(r, c, axis) for r in runs] for c in CONTROLLERS]
        finite = [v for d in data for v in d if math.isfinite(v)] or [1.0]
        top = 1.05 * max(finite)
        box = ax.boxplot([finite_or(d, top) for d in data], whis=(5, 95), patch_artist=True,
                         labels=[c.upper() for c in CONTROLLERS])
        for patch, c in zip(box["boxes"], CONTROLLERS):
            patch.set_facecolor(COLORS[c])
            patch.set_alpha(0.4)
        ax.set_ylabel(f"max |{symbol} error| [m]")
        ax.grid(True, axis="y")
    for ax, (key, label) in zip(axes[1][:2], [("current_speed_m_s", "current speed [m/s]"),
                                              ("delay_s", "navigation delay [s]")]):
        for c in CONTROLLERS:
            worst = [error(r, c) for r in runs]
            finite = [v for v in worst if math.isfinite(v)] or [1.0]
            ax.scatter([r["conditions"][key] for r in runs], finite_or(worst, 1.05 * max(finite)), s=8,
                       color=COLORS[c], alpha=0.6, label=c.upper())
        ax.set_xlabel(label)
        ax.set_ylabel("worst-axis max |error| [m]")
        ax.grid(True)
        ax.legend(loc="upper left")
    ax = axes[1][2]
    n, b = [error(r, "nitsmc") for r in runs], [error(r, "bsc") for r in runs]
    finite = [v for v in n + b if math.isfinite(v)] or [1.0]
    top = 1.05 * max(finite)
    ax.scatter(finite_or(b, top), finite_or(n, top), s=8, color="tab:purple", alpha=0.6)
    ax.plot([0, top], [0, top], color="black", linestyle="--", linewidth=1)
    ax.set_xlabel("BSC worst-axis max |error| [m]")
    ax.set_ylabel("NITSMC, same run [m]")
    ax.set_title("below the line: NITSMC better")
    ax.grid(True)
    fig.suptitle(f"{len(runs)} paired runs, {settings['scenario']}, {settings['duration_s']:g} s, "
                 f"{settings['actuators']}; errors after {settings['steady_from_s']:g} s")
    fig.tight_layout()
    save(fig, folder, "campaign_errors.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
