#!/usr/bin/env python3
"""The closed loop of `quv-sim run` in plain Python 3 + numpy: the same plant (plant.py), law
(law.py), trajectories and parameters, ideal actuators (the law's wrench clipped to the actuator
limit), writing the same trajectory.csv with Python's csv module. A scalar loop over the control
steps, as a user would write it; this is the yardstick of tools/speed-vs-python.sh, and
tests/tools/python_reference_matches.sh holds it to quv-sim's trajectory.

usage: run.py [--scenario helix] [--duration 800] [--dt 0.01] [--control-hz 100]
              [--params tools/params/defaults.json] --out DIR
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

import law
import params as params_file
import trajectories
from plant import Plant

HEADER = ["t", "xi", "eta", "zeta", "phi", "theta", "u", "v", "w", "p", "q", "xi_d", "eta_d", "zeta_d",
          "phi_d", "theta_d", "w_d", "U1", "U2", "U3", "flags"]
NAV = [0, 1, 2, 3, 4, 6, 7, 8, 9, 10]  # x's entries that make the navigation state (psi, r left out)
PHYSICAL = [1e7, 1e7, 1e7, 1e6, 1e6, 1e3, 1e3, 1e3, 1e4, 1e4]  # beyond these the run has diverged


def side_cut(u, limit):
    return 1 if u > limit else (-1 if u < -limit else 0)


def run(scenario, duration_s, dt_s, control_hz, prm, out_path):
    per_control = round(1.0 / (control_hz * dt_s))
    control_dt = per_control * dt_s
    n_control = math.floor(duration_s / control_dt + 1e-9)
    plant = Plant(prm["plant"])
    controller = law.Controller(prm)
    reference = trajectories.SCENARIOS[scenario]
    limit = prm["actuator_limit"]
    x0 = trajectories.INITIAL_STATE[scenario]
    x = np.array(x0[:5] + [0.0] + x0[5:] + [0.0])
    with open(out_path, "w", newline="") as f:
        out = csv.writer(f, lineterminator="\n")
        out.writerow(HEADER)
        for k in range(n_control + 1):
            t = k * control_dt
            nav = x[NAV].tolist()
            if not all(abs(v) <= lim for v, lim in zip(nav, PHYSICAL)):
                print(f"run.py: the run diverged at t = {t:.3f} s", file=sys.stderr)
                return 1
            pos, vel, acc = reference(t)
            U, d, flags = controller.step(nav, pos, vel, acc, control_dt)
            applied = [max(-limit[i], min(limit[i], U[i])) for i in range(3)]
            controller.report_saturation([side_cut(U[i], limit[i]) for i in range(3)])
            out.writerow([t] + nav + pos + [d["phi_d"], d["theta_d"], d["w_d"]] + applied + [flags])
            if k == n_control:
                break
            tau = np.array([0.0, 0.0, applied[0], applied[1], applied[2], 0.0])
            for _ in range(per_control):
                x = plant.rk4_step(x, tau, dt_s)
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="helix", choices=sorted(trajectories.SCENARIOS))
    ap.add_argument("--duration", type=float, default=800.0, help="simulated time, s")
    ap.add_argument("--dt", type=float, default=0.01, help="plant RK4 step, s")
    ap.add_argument("--control-hz", type=float, default=100.0)
    ap.add_argument("--params", default=params_file.DEFAULTS, help="a quv-sim parameter file")
    ap.add_argument("--out", required=True, help="directory for trajectory.csv")
    a = ap.parse_args()
    ratio = 1.0 / (a.control_hz * a.dt)
    if not (a.dt > 0 and a.duration > 0 and a.control_hz > 0) or abs(ratio - round(ratio)) > 1e-6 * ratio:
        ap.error("dt, duration and control rate must be positive, the control period a whole number of steps")
    os.makedirs(a.out, exist_ok=True)
    return run(a.scenario, a.duration, a.dt, a.control_hz, params_file.load(a.params),
               os.path.join(a.out, "trajectory.csv"))


if __name__ == "__main__":
    sys.exit(main())
