"""The control law of docs/control.md, one step at a time: the reference (16), the tracking errors
(18), the outer Lyapunov law (24), the low-pass alpha-dot, the NITSMC inner loop (25)-(29), the
model inversion (28) and the output limit with its anti-windup. Plain Python floats: the law is
scalar equations.

Flags are the bits of quv-sim's trajectory.csv flags column.
"""
import math

REF_HOVER, REF_DESCENDING, REF_TILT_LIMIT = 1, 2, 4
LIMITED = (1 << 10, 1 << 11, 1 << 12)  # U1, U2, U3 cut by the output limit
INVALID_STATE = 1 << 8
REJECTED = INVALID_STATE | REF_TILT_LIMIT


def desired_motion(vel, acc, min_planar_speed, max_tilt):
    """w_d, phi_d, theta_d, their sines/cosines, p_d, q_d and the reference flags."""
    xd, yd, zd = vel
    xdd, ydd, zdd = acc
    d = {"w_d": 0.0, "phi_d": 0.0, "theta_d": 0.0, "sphi_d": 0.0, "cphi_d": 1.0, "stheta_d": 0.0,
         "ctheta_d": 1.0, "ttheta_d": 0.0, "p_d": 0.0, "q_d": 0.0, "flags": 0}
    rho2 = xd * xd + zd * zd
    rho = math.sqrt(rho2)
    speed2 = rho2 + yd * yd
    sigma = -1.0 if zd < 0.0 else 1.0
    if zd < 0.0:
        d["flags"] |= REF_DESCENDING
    if rho < min_planar_speed:  # hover or pure sway: level, only zeta_dot survives
        d["w_d"] = zd
        d["flags"] |= REF_HOVER
        if abs(yd) >= min_planar_speed:
            d["flags"] |= REF_TILT_LIMIT
        return d
    speed = math.sqrt(speed2)
    d["w_d"] = sigma * speed
    d["theta_d"] = math.atan2(sigma * xd, sigma * zd)
    d["phi_d"] = -math.atan2(sigma * yd, rho)
    if abs(d["theta_d"]) > max_tilt or abs(d["phi_d"]) > max_tilt:
        d["flags"] |= REF_TILT_LIMIT
        d["theta_d"] = d["phi_d"] = 0.0
        return d
    d["stheta_d"] = sigma * xd / rho
    d["ctheta_d"] = sigma * zd / rho
    d["ttheta_d"] = xd / zd
    d["sphi_d"] = -sigma * yd / speed
    d["cphi_d"] = rho / speed
    theta_d_dot = (xdd * zd - xd * zdd) / rho2
    phi_d_dot = sigma * (yd * (xd * xdd + zd * zdd) - ydd * rho2) / (rho * speed2)
    d["q_d"] = theta_d_dot / d["cphi_d"]
    d["p_d"] = phi_d_dot - d["q_d"] * d["sphi_d"] * d["ttheta_d"]
    return d


def sig(x, r):
    """sig(x)^r = |x|^r sgn(x)."""
    return math.copysign(abs(x) ** r, x) if x != 0.0 else 0.0


def sat(s, boundary):
    return max(-1.0, min(1.0, s / boundary))


def clamp_side(demand, applied):
    return 1 if demand > applied else (-1 if demand < applied else 0)


class Controller:
    """Outer law + NITSMC inner loop + model inversion, with the C++ controller's state: the
    integrals e1, the alpha filters, and the last step's e2 and saturation sides (the integral of
    a step is taken at the start of the next, once the actuators said where they cut)."""

    def __init__(self, params):
        self.model = params["model"]
        self.outer = params["outer"]
        self.gains = params["nitsmc"]
        self.tau = params["filter_tau_s"]
        self.min_planar_speed = params["min_planar_speed"]
        self.max_tilt = params["max_tilt"]
        self.max_attitude = params["max_attitude"]
        self.limit = params["output_limit"]
        self.e1 = [0.0, 0.0, 0.0]
        self.filtered = [0.0, 0.0, 0.0]
        self.primed = False
        self.pending = None  # (e2, dt, own sides) of the last accepted step
        self.actuator_sides = [0, 0, 0]
        self.accepted = False

    def report_saturation(self, sides):
        if self.accepted:
            self.actuator_sides = list(sides)

    def _integrate(self):
        e2, dt, own = self.pending
        for i in range(3):
            side = own[i] if own[i] != 0 else self.actuator_sides[i]
            if (side > 0 and e2[i] < 0.0) or (side < 0 and e2[i] > 0.0):
                continue  # conditional integration: not toward a limited side
            self.e1[i] += e2[i] * dt

    def step(self, x, pos_d, vel_d, acc_d, dt):
        """x = (xi, eta, zeta, phi, theta, u, v, w, p, q). Returns (U, desired, flags)."""
        xi, eta, zeta, phi, theta, u, v, w, p, q = x
        # A rejected step outputs zero and changes no state; the last accepted step's integral
        # stays pending for the next one.
        self.accepted = False
        if not (abs(phi) < self.max_attitude and abs(theta) < self.max_attitude):
            return [0.0, 0.0, 0.0], {"w_d": 0.0, "phi_d": 0.0, "theta_d": 0.0}, INVALID_STATE
        d = desired_motion(vel_d, acc_d, self.min_planar_speed, self.max_tilt)
        flags = d["flags"]
        if flags & REJECTED:
            return [0.0, 0.0, 0.0], d, flags
        if self.pending is not None:
            self._integrate()

        sf, cf = math.sin(phi), math.cos(phi)
        st, ct = math.sin(theta), math.cos(theta)
        tt = st / ct
        # Tracking errors in the body frame, e^B = J1(phi, theta, 0)^T (p - p_d).
        ex, ey, ez = xi - pos_d[0], eta - pos_d[1], zeta - pos_d[2]
        xi_b = ct * ex - st * ez
        eta_b = sf * st * ex + cf * ey + sf * ct * ez
        zeta_b = cf * st * ex - sf * ey + cf * ct * ez
        # sin(phi_e), sin(theta_e), cos(theta_e) from the angle-difference identities.
        sphi_e = sf * d["cphi_d"] - cf * d["sphi_d"]
        stheta_e = st * d["ctheta_d"] - ct * d["stheta_d"]
        ctheta_e = ct * d["ctheta_d"] + st * d["stheta_d"]

        # Outer law (24): the virtual controls.
        g = self.outer
        w_d = d["w_d"]
        vmax = g["max_travel_speed_m_s"]
        alpha_w = max(-vmax, min(vmax, w_d * (sf * d["sphi_d"] + cf * d["cphi_d"] * ctheta_e) - g["k1"] * zeta_b))
        alpha_p = (d["p_d"] - q * sf * tt + d["q_d"] * d["sphi_d"] * d["ttheta_d"] + w_d * ctheta_e * eta_b
                   - g["k2"] * sphi_e)
        alpha_q = (d["q_d"] * d["cphi_d"] - w_d * d["cphi_d"] * xi_b - g["k3"] * stheta_e) / cf
        alpha = (alpha_w, alpha_p, alpha_q)

        # alpha-dot from a first-order lag (time constant tau, exact for a held input); the first
        # step only seeds the filters.
        gain = 1.0 - math.exp(-dt / self.tau)
        alpha_dot = [0.0, 0.0, 0.0]
        for i in range(3):
            if self.primed:
                change = gain * (alpha[i] - self.filtered[i])
                self.filtered[i] += change
                alpha_dot[i] = change / dt
            else:
                self.filtered[i] = alpha[i]
        self.primed = True

        # NITSMC per channel: s = e1 + sig(e2)^(a/b) / beta,
        # nu_dot = alpha_dot - beta (b/a) sig(e2)^(2 - a/b) - h sat(s / boundary).
        rate = (w, p, q)
        e2 = [rate[i] - alpha[i] for i in range(3)]
        accel = []
        for i in range(3):
            c = self.gains[i]
            r = c["a"] / c["b"]
            s = self.e1[i] + sig(e2[i], r) / c["beta"]
            accel.append(alpha_dot[i] - c["beta"] * (c["b"] / c["a"]) * sig(e2[i], 2.0 - r)
                         - c["h"] * sat(s, c["boundary"]))

        # Model inversion (28) with the controller's own vehicle model (eq. 15's heave, roll and
        # pitch rows).
        m = self.model
        bmw = m["B"] - m["W"]
        f1 = m["Z_w"] * w + (m["m"] - m["X_udot"]) * q * u - (m["m"] - m["Y_vdot"]) * p * v + cf * ct * bmw
        f2 = m["K_p"] * p - (m["Y_vdot"] - m["Z_wdot"]) * v * w - m["B"] * m["z_B"] * ct * sf
        f3 = m["M_q"] * q + (m["X_udot"] - m["Z_wdot"]) * u * w - m["B"] * m["z_B"] * st
        demand = [(m["m"] - m["Z_wdot"]) * accel[0] - f1,
                  (m["I_x"] - m["K_pdot"]) * accel[1] - f2,
                  (m["I_y"] - m["M_qdot"]) * accel[2] - f3]

        U = [max(-self.limit[i], min(self.limit[i], demand[i])) for i in range(3)]
        for i in range(3):
            if U[i] != demand[i]:
                flags |= LIMITED[i]
        self.pending = (e2, dt, [clamp_side(demand[i], U[i]) for i in range(3)])
        self.actuator_sides = [0, 0, 0]
        self.accepted = True
        return U, d, flags
