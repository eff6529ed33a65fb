"""The paper's reference trajectories with their first and second derivatives: the helix (39),
the aggressive curve (40) and the depth steps (38). Each returns (pos, vel, acc), three lists."""
import math


def _sine(A, w, t):
    s, c = math.sin(w * t), math.cos(w * t)
    return A * s, A * w * c, -A * w * w * s


def _cosine(A, w, t):
    s, c = math.sin(w * t), math.cos(w * t)
    return A * c, -A * w * s, -A * w * w * c


def _ramp(v, t):
    return v * t, v, 0.0


def _tanh_step(A, k, t0, c, t):
    th = math.tanh(k * (t - t0))
    sech2 = 1.0 - th * th
    return A * th + c, A * k * sech2, -2.0 * A * k * k * th * sech2


def _point(*axes):
    return [a[0] for a in axes], [a[1] for a in axes], [a[2] for a in axes]


def helix(t):
    return _point(_sine(10.0, 0.01, t), _cosine(10.0, 0.01, t), _ramp(0.3, t))


def aggressive(t):
    return _point(_sine(10.0, 0.02, t), _cosine(8.0, 0.03, t), _ramp(0.3, t))


def depth(t):
    if t <= 5.0:
        z = _tanh_step(5.0, 100.0, 0.0, 0.0, t)
    elif t <= 10.0:
        z = _tanh_step(5.0, 100.0, 5.0, 5.0, t)
    elif t <= 15.0:
        z = _tanh_step(-15.0, 100.0, 10.0, 10.0, t)
    else:
        z = _tanh_step(5.0, 100.0, 15.0, -5.0, t)
    return _point((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), z)


SCENARIOS = {"helix": helix, "aggressive": aggressive, "depth": depth}

# Initial state (xi, eta, zeta, phi, theta, u, v, w, p, q) of each scenario.
INITIAL_STATE = {
    "helix": [0.0, 8.0, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0],
    "aggressive": [5.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    "depth": [0.0] * 10,
}
