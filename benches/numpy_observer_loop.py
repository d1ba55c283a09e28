"""The closed loops of benches/numpy_observers.py: the vessel (6)-(7), (10)-(12)
with the disturbance (42), the desired trajectory (13)-(14), the FTDO (29)-(30)
with the FTDO-ISMC law (31) and the FTUO (36)-(38) with the completed FTUO-ISMC
law (39) (errata E11), integrated by classical RK4 as lanes of one vectorised
integration. Written from the paper's equations and docs/errata.md, sharing
no code with the crate; numpy_observers.py measures and compares the runs.
"""

import os
import tomllib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LAWS = ("ftdo-ismc", "ftuo-ismc")
STEPS = (1e-3, 5e-4, 2.5e-4)
FINEST = STEPS[-1]
# The round-off probes: x(0), phi(0) and x_d(0) (state indices 0, 2, 6)
# moved by one ulp up and down, each run beside the unperturbed one at every
# step.
PERTURBATIONS = ((0, 1), (0, -1), (2, 1), (2, -1), (6, 1), (6, -1))



def load_scenario(name):
    """The scenario file scenarios/<name>.toml: the Section 5 parameters
    (errata R1, R3), initial states (Section 5, case 1), d(t) of (42) and
    tau_d of (14)."""
    with open(os.path.join(ROOT, "scenarios", f"{name}.toml"), "rb") as f:
        sc = tomllib.load(f)
    assert sc["law"] == name, sc["law"]
    assert sc["disturbance"]["kind"] == "sinusoidal"
    assert "plant" not in sc and "actuator" not in sc and "noise" not in sc
    return sc


def mass_matrix(v):
    """M of (10) with the symmetric reading Y_rdot = N_vdot (errata E2)."""
    return np.array([
        [v["m"] - v["x_u_dot"], 0.0, 0.0],
        [0.0, v["m"] - v["y_v_dot"], v["m"] * v["x_g"] - v["y_r_dot"]],
        [0.0, v["m"] * v["x_g"] - v["n_v_dot"], v["i_z"] - v["n_r_dot"]],
    ])


class Vessel:
    """CyberShip II (errata R1): M of (10), and (C(nu) + D(nu)) nu of
    (11)-(12) with the corrected c13 (errata E3) and d22 (errata E4),
    evaluated on lanes of shape (L, 3)."""

    def __init__(self, v):
        self.p = dict(v)
        self.M = mass_matrix(v)
        self.Minv = np.linalg.inv(self.M)

    def hydro(self, nu):
        """(C(nu) + D(nu)) nu of (7), (11)-(12), per lane."""
        p, M = self.p, self.M
        u, v, r = nu[:, 0], nu[:, 1], nu[:, 2]
        au, av, ar = np.abs(u), np.abs(v), np.abs(r)
        c13 = -(M[1, 1] * v + M[1, 2] * r)
        c23 = M[0, 0] * u
        d11 = -p["x_u"] - p["x_abs_u_u"] * au - p["x_uuu"] * u * u
        d22 = -p["y_v"] - p["y_abs_v_v"] * av - p["y_abs_r_v"] * ar
        d23 = -p["y_r"] - p["y_abs_v_r"] * av - p["y_abs_r_r"] * ar
        d32 = -p["n_v"] - p["n_abs_v_v"] * av - p["n_abs_r_v"] * ar
        d33 = -p["n_r"] - p["n_abs_v_r"] * av - p["n_abs_r_r"] * ar
        out = np.empty_like(nu)
        out[:, 0] = c13 * r + d11 * u
        out[:, 1] = c23 * r + d22 * v + d23 * r
        out[:, 2] = -c13 * u - c23 * v + d32 * v + d33 * r
        return out

    def minv(self, x):
        """M^-1 x per lane, M of (10)."""
        return x @ self.Minv.T

    def mass(self, x):
        """M x per lane, M of (10)."""
        return x @ self.M.T


def rotations(phi):
    """R(phi) of (8), one 3 x 3 matrix per entry of phi."""
    c, s = np.cos(phi), np.sin(phi)
    R = np.zeros((len(phi), 3, 3))
    R[:, 0, 0], R[:, 0, 1], R[:, 1, 0], R[:, 1, 1], R[:, 2, 2] = c, -s, s, c, 1.0
    return R


def apply(R, x):
    """R x per row: R of shape (n, 3, 3), x of shape (n, 3). With R^T
    (R.transpose(0, 2, 1)) it is the paper's R^-1 of (24), (31), (39)
    (errata R2)."""
    return np.matmul(R, x[:, :, None])[:, :, 0]


def skew_sigma(sigma):
    """S(sigma_3) sigma of (9), (17), (35), per row (errata R2)."""
    out = np.zeros_like(sigma)
    out[:, 0] = -sigma[:, 2] * sigma[:, 1]
    out[:, 1] = sigma[:, 2] * sigma[:, 0]
    return out


def spow(x, a):
    """The signed power |x|^a sign(x), componentwise (Lemma 1, after (3))."""
    return np.sign(x) * np.abs(x) ** a


class Lanes:
    """Per-lane parameters of the laws: the exponents (3) of rho, the gains
    of (23), the reaching law of (24)/(31)/(39), the observer gains of
    (29)/(37), the disturbance (42), tau_d of (14) and the step h."""

    def __init__(self, scenarios, lanes):
        n = len(lanes)
        self.names = [name for name, _, _ in lanes]
        self.h = np.array([h for _, h, _ in lanes])
        self.perturbation = [pert for _, _, pert in lanes]
        self.ftuo = np.array([name == "ftuo-ismc" for name in self.names])
        col = lambda f: np.array([f(scenarios[name]) for name in self.names])
        rho = col(lambda s: s["fixed_time"]["rho"])
        self.r1 = (rho / (2 - rho))[:, None]
        self.r2 = rho[:, None]
        self.r1p = ((4 - 3 * rho) / (2 - rho))[:, None]
        self.r2p = ((4 - 3 * rho) / (3 - 2 * rho))[:, None]
        ft = lambda key: col(lambda s: s["fixed_time"][key])[:, None]
        self.k1, self.k1p, self.k1pp = ft("k1"), ft("k1_prime"), ft("k1_double_prime")
        self.k2, self.k2p, self.k2pp = ft("k2"), ft("k2_prime"), ft("k2_double_prime")
        rc = lambda key: col(lambda s: s["reaching"][key])[:, None]
        self.xi1, self.xi2, self.alpha, self.beta = rc("xi_1"), rc("xi_2"), rc("alpha"), rc("beta")
        ob = lambda key: col(lambda s: s["observer"][key])
        self.lam1, self.lam2 = ob("lambda_1"), ob("lambda_2")
        self.obs_beta, self.gamma = ob("beta"), ob("gamma")
        dist = lambda key: col(lambda s: s["disturbance"][key])
        self.d_amp, self.d_w, self.d_ph = dist("amplitude"), dist("angular_frequency"), dist("phase")
        ref = lambda key: col(lambda s: s["reference"][key])
        self.ref_surge, self.ref_sway = ref("surge"), ref("sway")
        self.ref_yaw, self.ref_w = ref("yaw"), ref("angular_frequency")
        assert self.d_amp.shape == (n, 3)

    def disturbance(self, t):
        """d(t) of (42): a_i sin(w_i t + phi_i), per lane."""
        return self.d_amp * np.sin(self.d_w * t[:, None] + self.d_ph)

    def thrust_d(self, t):
        """tau_d(t) = [5, 2 cos^2(0.1 pi t), sin^2(0.1 pi t)] of (14), Section 5."""
        out = np.empty((len(t), 3))
        c, s = np.cos(self.ref_w * t), np.sin(self.ref_w * t)
        out[:, 0] = self.ref_surge
        out[:, 1] = self.ref_sway * c * c
        out[:, 2] = self.ref_yaw * s * s
        return out


def closed_loop(vessel, lanes, t, x):
    """The right-hand side of the 21-state closed loop, per lane, and what is
    recorded at this state: plant (6)-(7) with d of (42) (nu' = M^-1(tau - N)
    + R^T d), desired trajectory (13)-(14) (the same model, tau_d, no d),
    z' = u_n of (22)-(23) (errata E1), and the observer: FTDO (29) with
    chi_0 = sigma_e - chi (errata E7) under the law (31), or FTUO (37) with
    e_0 = sigma_e - e under the completed law (39) (errata E11), which uses
    M and the desired model only (errata E13). Theta of (17) and Theta_d of
    (19) are evaluated as printed, (C + D)(R^T sigma) R^T sigma. The plant
    and desired rows are stacked so that each operation runs once."""
    n = x.shape[0]
    L = lanes
    eta, nu = x[:, 0:3], x[:, 3:6]
    eta_d, nu_d = x[:, 6:9], x[:, 9:12]
    z, obs, est = x[:, 12:15], x[:, 15:18], x[:, 18:21]
    R2 = rotations(np.concatenate((eta[:, 2], eta_d[:, 2])))  # [R; R_d]
    R2t = R2.transpose(0, 2, 1)
    R, Rt, Rd = R2[:n], R2t[:n], R2[n:]
    d = L.disturbance(t)
    tau_d = L.thrust_d(t)
    sig2 = apply(R2, np.concatenate((nu, nu_d)))  # sigma = R nu, sigma_d (15)
    sigma, sigma_d = sig2[:n], sig2[n:]
    back = apply(np.concatenate((R2t, Rt)), np.concatenate((sig2, d)))  # R^T sigma, R_d^T sigma_d, R^T d
    hyd = vessel.hydro(np.concatenate((back[:2 * n], nu, nu_d)))
    mi = vessel.minv(np.concatenate((hyd[:2 * n], hyd[2 * n:3 * n], tau_d)))
    rot = apply(np.concatenate((R2, R, Rd)), mi)
    s2 = skew_sigma(sig2)
    th2 = s2 - rot[:2 * n]  # Theta (17), Theta_d (19)
    theta_p, theta_d = th2[:n], th2[n:]
    s_sigma = s2[:n]
    phi = d - rot[2 * n:3 * n]  # Phi of (36): the plant's own C and D, plus d
    feed_d = rot[3 * n:]  # R_d M^-1 tau_d
    eta_e = eta - eta_d
    sigma_e = sigma - sigma_d
    surf = sigma_e + z
    u_n = (L.k1 * spow(eta_e, L.r1) + L.k1p * eta_e + L.k1pp * spow(eta_e, L.r1p)
           + L.k2 * spow(sigma_e, L.r2) + L.k2p * sigma_e + L.k2pp * spow(sigma_e, L.r2p))
    reach = L.xi1 * spow(surf, L.alpha) + L.xi2 * spow(surf, L.beta)
    f = L.ftuo[:, None]
    theta_e = theta_p - theta_d  # (21)
    # (31) FTDO-ISMC: R_d M^-1 tau_d - Theta_e - u_n - d_hat - reach;
    # (39) completed FTUO-ISMC: R_d M^-1 tau_d + Theta_d - S(sigma_3) sigma - Phi_hat - u_n - reach.
    b = np.where(f, feed_d + theta_d - s_sigma - est - u_n - reach,
                 feed_d - theta_e - u_n - est - reach)
    tau = vessel.mass(apply(Rt, b))  # tau = M R^T b
    # Observers (29) / (37), x0 = chi_0 or e_0.
    x0 = sigma_e - obs
    psi = L.lam1 * spow(x0, 0.5) + L.lam2 * spow(x0, L.gamma)
    feed = apply(R, vessel.minv(tau))  # R M^-1 tau
    obs_dot = np.where(f, feed - feed_d - theta_d + s_sigma + est + psi,
                       feed - feed_d + theta_e + est + psi)
    dx = np.empty_like(x)
    dx[:, 0:3] = sigma
    dx[:, 3:6] = vessel.minv(tau - hyd[2 * n:3 * n]) + back[2 * n:]
    dx[:, 6:9] = sigma_d
    dx[:, 9:12] = vessel.minv(tau_d - hyd[3 * n:])
    dx[:, 12:15] = u_n
    dx[:, 15:18] = obs_dot
    dx[:, 18:21] = L.obs_beta * np.sign(x0)
    truth = np.where(f, phi, d)
    return dx, (eta_e, sigma_e, surf, tau, est, truth)


def initial_state(vessel, lanes, scenarios):
    """x(0): eta, nu, eta_d, nu_d of case 1 (Section 5), z(0) = 0, and the
    observer state chi(0) = e(0) = sigma_e(0) of (20), estimate 0 (errata R7).
    A lane with a perturbation (index, direction) has that state component
    (x, phi or x_d) moved by one ulp up or down (the round-off probe)."""
    x = np.zeros((len(lanes.names), 21))
    for i, name in enumerate(lanes.names):
        ini = scenarios[name]["initial"]
        x[i, 0:3], x[i, 3:6] = ini["eta"], ini["nu"]
        x[i, 6:9], x[i, 9:12] = ini["eta_d"], ini["nu_d"]
        if lanes.perturbation[i] is not None:
            k, direction = lanes.perturbation[i]
            x[i, k] = np.nextafter(x[i, k], direction * np.inf)
    x[:, 15:18] = apply(rotations(x[:, 2]), x[:, 3:6]) - apply(rotations(x[:, 8]), x[:, 9:12])
    return x


def integrate(scenarios):
    """Classical RK4 of every (law, h, probe) lane over the horizon, the law
    and observer evaluated in every stage (errata R4), t = k h, recording
    every 0.01 s. Ticks run at the finest step; on each tick the lanes whose
    step is due (every tick for h/4, every other for h/2, every fourth for h)
    take one RK4 step together. Returns the lanes, per lane the records and
    the peak |tau| over the first stage of every step."""
    vessel = Vessel(scenarios[LAWS[0]]["vessel"])
    for name in LAWS:
        assert scenarios[name]["vessel"] == vessel.p
    horizon = scenarios[LAWS[0]]["sim"]["horizon"]
    interval = scenarios[LAWS[0]]["sim"]["record_interval"]
    spec = [(name, h, pert) for name in LAWS for h in STEPS for pert in (None,) + PERTURBATIONS]
    lanes = Lanes(scenarios, spec)
    every = np.array([round(h / FINEST) for h in lanes.h])  # ticks per step
    steps = np.array([round(horizon / h) for h in lanes.h])
    stride = np.array([round(interval / h) for h in lanes.h])
    ticks = round(horizon / FINEST)
    x = initial_state(vessel, lanes, scenarios)
    n = len(lanes.names)
    records = [[] for _ in range(n)]
    peak_step = np.zeros((n, 3))
    # The lanes due on a tick depend on the tick modulo the coarsest ratio.
    period = int(every.max())
    groups = []
    for phase in range(period):
        idx = np.flatnonzero(phase % every == 0)
        groups.append((idx, Lanes(scenarios, [spec[i] for i in idx])))

    def record(i, k, xi, aux, j):
        records[i].append((k * interval, xi[0:3].copy(), xi[3:6].copy())
                          + tuple(a[j].copy() for a in aux))

    for tick in range(ticks):
        idx, sub = groups[tick % period]
        k_step = tick // every[idx]
        t = k_step * sub.h
        h = sub.h[:, None]
        xs = x[idx]
        k1, aux = closed_loop(vessel, sub, t, xs)
        for j in np.flatnonzero(k_step % stride[idx] == 0):
            record(idx[j], k_step[j] // stride[idx[j]], xs[j], aux, j)
        peak_step[idx] = np.maximum(peak_step[idx], np.abs(aux[3]))
        k2, _ = closed_loop(vessel, sub, t + sub.h / 2, xs + h / 2 * k1)
        k3, _ = closed_loop(vessel, sub, t + sub.h / 2, xs + h / 2 * k2)
        k4, _ = closed_loop(vessel, sub, t + sub.h, xs + h * k3)
        x[idx] = xs + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    _, aux = closed_loop(vessel, lanes, steps * lanes.h, x)
    for i in range(n):
        record(i, steps[i] // stride[i], x[i], aux, i)
    return lanes, records, peak_step


