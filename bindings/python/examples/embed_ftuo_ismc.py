"""FTUO-ISMC embedded in a Python loop at 50 Hz: the Python twin of the Rust
example (a), ``examples/embedded_ftuo_ismc.rs``.

The vessel software samples η and ν every 20 ms, the law (39) with the
observer (37) computes τ, and τ is held until the next sample. The "real"
vessel is written here with NumPy: CyberShip II by eqs. (6)–(7), (10)–(12)
under the disturbance (42), integrated by this file's own classical RK4 at
1 ms, sharing no code with the crate. The law knows only the inertia M and
what the reference model hands it. Gains and initial state of Section 5.3.

    python bindings/python/examples/embed_ftuo_ismc.py
"""

from __future__ import annotations

import math

import numpy as np

import asv_fixed_time as asv

PERIOD = 0.02  # 50 Hz
SUBSTEPS = 20  # plant RK4 at 1 ms


class NumpyVessel:
    """CyberShip II, eqs. (6)-(7) with M (10), C(nu) (11), D(nu) (12)."""

    def __init__(self, p: dict[str, float]):
        self.p = p
        m, xg = p["m"], p["x_g"]
        self.M = np.array(
            [
                [m - p["x_u_dot"], 0.0, 0.0],
                [0.0, m - p["y_v_dot"], m * xg - p["y_r_dot"]],
                [0.0, m * xg - p["n_v_dot"], p["i_z"] - p["n_r_dot"]],
            ]
        )
        self.M_inv = np.linalg.inv(self.M)

    def coriolis(self, nu: np.ndarray) -> np.ndarray:
        p, (u, v, r) = self.p, nu
        m, xg = p["m"], p["x_g"]
        c13 = -(m - p["y_v_dot"]) * v - (m * xg - p["y_r_dot"]) * r
        c23 = (m - p["x_u_dot"]) * u
        return np.array([[0.0, 0.0, c13], [0.0, 0.0, c23], [-c13, -c23, 0.0]])

    def damping(self, nu: np.ndarray) -> np.ndarray:
        p, (u, v, r) = self.p, np.abs(nu)
        uu = nu[0]
        d11 = -p["x_u"] - p["x_abs_u_u"] * u - p["x_uuu"] * uu * uu
        d22 = -p["y_v"] - p["y_abs_v_v"] * v - p["y_abs_r_v"] * r
        d23 = -p["y_r"] - p["y_abs_v_r"] * v - p["y_abs_r_r"] * r
        d32 = -p["n_v"] - p["n_abs_v_v"] * v - p["n_abs_r_v"] * r
        d33 = -p["n_r"] - p["n_abs_v_r"] * v - p["n_abs_r_r"] * r
        return np.array([[d11, 0.0, 0.0], [0.0, d22, d23], [0.0, d32, d33]])

    def rhs(self, x: np.ndarray, tau: np.ndarray, d: np.ndarray) -> np.ndarray:
        phi, nu = x[2], x[3:]
        R = rotation(phi)
        eta_dot = R @ nu
        nu_dot = self.M_inv @ (tau - self.coriolis(nu) @ nu - self.damping(nu) @ nu) + R.T @ d
        return np.concatenate([eta_dot, nu_dot])


def rotation(phi: float) -> np.ndarray:
    """R(phi) of eq. (8)."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def disturbance(t: float) -> np.ndarray:
    """Eq. (42)."""
    pi = math.pi
    return np.array(
        [
            9.0 * math.sin(0.1 * pi * t - pi / 5.0),
            6.0 * math.sin(0.3 * pi * t + pi / 6.0),
            3.0 * math.sin(0.2 * pi * t + pi / 3.0),
        ]
    )


def rk4(f, t: float, x: np.ndarray, h: float) -> np.ndarray:
    k1 = f(t, x)
    k2 = f(t + h / 2, x + h / 2 * k1)
    k3 = f(t + h / 2, x + h / 2 * k2)
    k4 = f(t + h, x + h * k3)
    return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def section_5_3_gains():
    """Lemma 1 with rho = 0.3 and k = 5, the reaching law and FTUO of 5.3."""
    return (
        asv.FixedTimeGains.uniform(0.3, 5.0),
        asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.1, beta=2.0),
        asv.ObserverGains.section_5_3(),
    )


def simulate(seconds: float = 20.0, gains=None):
    """Runs the loop; returns a dict of per-sample arrays: ``t``, ``error`` =
    max(|eta_e|inf, |sigma_e|inf) and ``eta_error`` = |eta_e|inf before tau
    is computed (n + 1 samples), the measurements ``y`` = (eta, nu) and the
    ``tau`` applied (n samples)."""
    vessel = asv.Vessel.cybership2()
    fixed_time, reaching, observer = gains or section_5_3_gains()
    law = asv.FtuoIsmc(asv.InertiaModel.of(vessel), fixed_time, reaching, observer)
    controller = asv.SampledController(law, max_substep=1e-3)
    reference = asv.ReferenceModel(
        vessel, eta_d=[1.0, 2.0, math.pi / 4], nu_d=[0.0, 0.0, 0.0], max_step=1e-3
    )
    plant = NumpyVessel(vessel.params())
    x = np.array([2.0, 1.0, math.pi / 2, 0.0, 0.0, 0.0])
    desired = reference.desired()
    h = PERIOD / SUBSTEPS
    samples = round(seconds / PERIOD)
    t_out, err_out, eta_out, y_out, tau_out = [], [], [], [], []
    for k in range(samples + 1):
        t = k * PERIOD
        eta, nu = x[:3].copy(), x[3:].copy()
        sigma_e = rotation(eta[2]) @ nu - rotation(desired.eta[2]) @ desired.nu
        t_out.append(t)
        eta_out.append(np.abs(eta - desired.eta).max())
        err_out.append(max(eta_out[-1], np.abs(sigma_e).max()))
        if k == samples:
            break
        tau = controller.step(PERIOD, eta, nu, desired)
        y_out.append(np.concatenate([eta, nu]))
        tau_out.append(tau)
        for j in range(SUBSTEPS):
            x = rk4(lambda s, z: plant.rhs(z, tau, disturbance(s)), t + j * h, x, h)
        desired = reference.advance(PERIOD)
    return {
        "t": np.array(t_out),
        "error": np.array(err_out),
        "eta_error": np.array(eta_out),
        "y": np.array(y_out),
        "tau": np.array(tau_out),
    }


if __name__ == "__main__":
    run = simulate()
    t, err, tau = run["t"], run["eta_error"], run["tau"]
    print("   t (s)   |eta_e|inf (m, rad)   tau (N, N, N m)")
    for k in range(0, len(tau) + 1, 50):
        j = min(k, len(tau) - 1)
        print(f"{t[k]:8.1f}   {err[k]:18.3e}   [{tau[j][0]:8.2f}, {tau[j][1]:8.2f}, {tau[j][2]:8.2f}]")
