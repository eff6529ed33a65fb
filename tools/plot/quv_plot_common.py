"""Shared reading and styling for the plot scripts (matplotlib, no display needed)."""
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DESIRED = dict(color="black", linestyle="--", linewidth=1.2)
COLORS = {"nitsmc": "tab:blue", "bsc": "tab:red"}


def read_csv(path):
    """Columns of a CSV with a header row, as lists of floats keyed by name."""
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        cols = {name: [] for name in header}
        for row in reader:
            for name, cell in zip(header, row):
                cols[name].append(float(cell))
    return cols


def read_json(path):
    with open(path) as f:
        return json.load(f)


def save(fig, folder, name):
    path = os.path.join(folder, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
