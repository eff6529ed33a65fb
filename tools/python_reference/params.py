"""The parameters of a run, read from the project's JSON parameter files: tools/params/defaults.json,
with a file of the user's over it (like quv-sim --params, any subset of the keys).

JSON has no infinity: a limit written as null means "no limit" and becomes math.inf here, as in
the C++ reader (docs/parameters.md).
"""
import json
import math
import os

DEFAULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "params", "defaults.json")


def _limit(x):
    return math.inf if x is None else float(x)


def _overlay(base, over):
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(base.get(key), dict):
            _overlay(base[key], value)
        else:
            base[key] = value


def load(path=DEFAULTS):
    with open(DEFAULTS) as f:
        doc = json.load(f)
    with open(path) as f:
        _overlay(doc, json.load(f))
    ctl = doc["controller"]
    return {
        "plant": {k: float(v) for k, v in doc["plant"].items()},
        "model": {k: float(v) for k, v in ctl["model"].items()},
        "outer": ctl["outer"],
        "nitsmc": [ctl["nitsmc"][c] for c in ("w", "p", "q")],
        "filter_tau_s": ctl["filter_tau_s"],
        "min_planar_speed": ctl["min_planar_speed_m_s"],
        "max_tilt": ctl["max_tilt_rad"],
        "max_attitude": ctl["max_attitude_rad"],
        "output_limit": [_limit(ctl["output_limit"][k]) for k in ("U1_N", "U2_Nm", "U3_Nm")],
        "actuator_limit": [_limit(doc["actuators"]["limit"][k]) for k in ("U1_N", "U2_Nm", "U3_Nm")],
    }
