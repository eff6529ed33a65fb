"""The simulated vehicle: Fossen's 6-DOF form M nu_dot + C(nu) nu + D nu + g(eta) = tau with the
paper's matrices (7)-(11), earth zeta axis up, yaw held at zero (psi = r = 0), and one RK4 step.

x = [xi, eta, zeta, phi, theta, psi, u, v, w, p, q, r]; tau = [0, 0, U1, U2, U3, 0].
"""
import math

import numpy as np


def skew(a):
    """S(a) with S(a) b = a x b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


class Plant:
    def __init__(self, p):
        self.p = p
        self.M = np.diag([p["m"] - p["X_udot"], p["m"] - p["Y_vdot"], p["m"] - p["Z_wdot"],
                          p["I_x"] - p["K_pdot"], p["I_y"] - p["M_qdot"], p["I_z"] - p["N_rdot"]])
        self.M_inv = np.linalg.inv(self.M)
        self.D = -np.diag([p["X_u"], p["Y_v"], p["Z_w"], p["K_p"], p["M_q"], p["N_r"]])
        self.inertia = np.array([p["I_x"], p["I_y"], p["I_z"]])

    def coriolis(self, nu):
        """C_RB(nu) + C_A(nu), both in Fossen's skew form (CG at the origin)."""
        p = self.p
        v1, v2 = nu[:3], nu[3:]
        a1 = np.array([p["X_udot"] * nu[0], p["Y_vdot"] * nu[1], p["Z_wdot"] * nu[2]])
        a2 = np.array([p["K_pdot"] * nu[3], p["M_qdot"] * nu[4], p["N_rdot"] * nu[5]])
        c_rb = np.zeros((6, 6))
        c_rb[:3, 3:] = -p["m"] * skew(v1)
        c_rb[3:, :3] = -p["m"] * skew(v1)
        c_rb[3:, 3:] = -skew(self.inertia * v2)
        c_a = np.zeros((6, 6))
        c_a[:3, 3:] = skew(a1)
        c_a[3:, :3] = skew(a1)
        c_a[3:, 3:] = skew(a2)
        return c_rb + c_a

    def restoring(self, eta):
        """g(eta): buoyancy B up, weight W down, centre of buoyancy z_B above the CG."""
        p = self.p
        cf, sf = math.cos(eta[3]), math.sin(eta[3])
        ct, st = math.cos(eta[4]), math.sin(eta[4])
        bmw = p["B"] - p["W"]
        return np.array([bmw * st, -bmw * ct * sf, -bmw * ct * cf,
                         p["z_B"] * p["B"] * ct * sf, p["z_B"] * p["B"] * st, 0.0])

    def derivative(self, x, tau):
        eta = x[:6].copy()
        nu = x[6:].copy()
        eta[5] = 0.0  # yaw held
        nu[5] = 0.0
        nu_dot = self.M_inv @ (tau - self.coriolis(nu) @ nu - self.D @ nu - self.restoring(eta))
        cf, sf = math.cos(eta[3]), math.sin(eta[3])
        ct, st, tt = math.cos(eta[4]), math.sin(eta[4]), math.tan(eta[4])
        R = np.array([[ct, sf * st, cf * st],  # J1(phi, theta, psi = 0): body to earth
                      [0.0, cf, -sf],
                      [-st, ct * sf, ct * cf]])
        J2 = np.array([[1.0, sf * tt, cf * tt],  # body rates to Euler-angle rates
                       [0.0, cf, -sf],
                       [0.0, sf / ct, cf / ct]])
        dx = np.empty(12)
        dx[:3] = R @ nu[:3]
        dx[3:6] = J2 @ nu[3:]
        dx[6:] = nu_dot
        dx[5] = 0.0
        dx[11] = 0.0
        return dx

    def rk4_step(self, x, tau, dt):
        k1 = self.derivative(x, tau)
        k2 = self.derivative(x + 0.5 * dt * k1, tau)
        k3 = self.derivative(x + 0.5 * dt * k2, tau)
        k4 = self.derivative(x + dt * k3, tau)
        return x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
