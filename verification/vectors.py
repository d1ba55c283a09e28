"""Reference vectors for the Rust implementation: inputs drawn with a fixed seed, outputs
evaluated with SymPy/mpmath at 30 significant digits from the exact binary values of the
(rounded, JSON-written) inputs, then rounded to the nearest double."""
import math
import random

import sympy as sp

import model as M

SEED = 20201015
CASES = 8
DIGITS = 30
MARGIN = 0.1        # |component| kept >= MARGIN where it enters |.|, sign or a fractional power


def F(xv):
    return sp.Float(xv, DIGITS)


def FV(xs):
    return [F(xv) for xv in xs]


def out_float(e):
    return float(sp.N(e, DIGITS))


def out_vec(v):
    return [out_float(e) for e in v]


def out_mat(A):
    return [[out_float(A[i, j]) for j in range(A.shape[1])] for i in range(A.shape[0])]


class Draw:
    def __init__(self, seed):
        self.rng = random.Random(seed)

    def uni(self, lo, hi):
        return round(self.rng.uniform(lo, hi), 6)

    def away(self, lim):
        """uniform in ±lim with |x| >= MARGIN."""
        while True:
            xv = self.uni(-lim, lim)
            if abs(xv) >= MARGIN:
                return xv

    def vec(self, lim, away=False):
        return [self.away(lim) if away else self.uni(-lim, lim) for _ in range(3)]

    def eta(self):
        return [self.uni(-5, 5), self.uni(-5, 5), self.uni(-math.pi, math.pi)]

    def lemma1(self):
        d = {"rho": self.uni(0.1, 0.9)}
        for k in M.LEMMA1_GAIN_KEYS:
            d[k] = self.uni(1, 8)
        return d

    def reaching(self):
        return {"xi_1": self.uni(1, 6), "xi_2": self.uni(1, 6),
                "alpha": self.uni(0.1, 0.9), "beta": self.uni(1.1, 3)}

    def observer(self):
        return {"lambda_1": [self.uni(1, 8) for _ in range(3)],
                "lambda_2": [self.uni(1, 8) for _ in range(3)],
                "observer_beta": [self.uni(1, 10) for _ in range(3)],
                "gamma": [self.uni(0.2, 2.0) for _ in range(3)]}


def _float_sigma(eta, nu):
    c, s = math.cos(eta[2]), math.sin(eta[2])
    return [c * nu[0] - s * nu[1], s * nu[0] + c * nu[1], nu[2]]


def _ok(xs):
    return all(abs(xv) >= MARGIN for xv in xs)


def tracking_state(dr):
    """eta, nu, eta_d, nu_d, z with eta_e, sigma_e, s = sigma_e + z away from zero."""
    while True:
        eta_d = dr.eta()
        eta_e = dr.vec(2, away=True)
        eta = [round(a + b, 6) for a, b in zip(eta_d, eta_e)]
        nu, nu_d = dr.vec(2, away=True), dr.vec(2, away=True)
        z = dr.vec(1)
        ee = [a - b for a, b in zip(eta, eta_d)]
        se = [a - b for a, b in zip(_float_sigma(eta, nu), _float_sigma(eta_d, nu_d))]
        s = [a + b for a, b in zip(se, z)]
        if _ok(ee) and _ok(se) and _ok(s):
            return {"eta": eta, "nu": nu, "eta_d": eta_d, "nu_d": nu_d, "z": z}


def _k(inp):
    return {k: F(inp[k]) for k in M.LEMMA1_GAIN_KEYS}


# --------------------------------------------------------------------------- generators
def gen_mass_matrix(dr, p):
    return {}, out_mat(M.mass_matrix(p))


def gen_mass_matrix_inverse(dr, p):
    return {}, out_mat(M.mass_inverse(p))


def gen_coriolis(dr, p):
    nu = dr.vec(2)
    return {"nu": nu}, out_mat(M.coriolis(FV(nu), p))


def gen_damping(dr, p):
    nu = dr.vec(2, away=True)
    return {"nu": nu}, out_mat(M.damping(FV(nu), p))


def gen_rotation(dr, p):
    phi = dr.uni(-math.pi, math.pi)
    return {"phi": phi}, out_mat(M.rotation(F(phi)))


def gen_skew(dr, p):
    r = dr.uni(-2, 2)
    return {"r": r}, out_mat(M.skew(F(r)))


def gen_plant_rhs(dr, p):
    inp = {"eta": dr.eta(), "nu": dr.vec(2, away=True), "tau": dr.vec(10), "disturbance": dr.vec(5)}
    eta_dot, nu_dot = M.plant_rhs(FV(inp["eta"]), FV(inp["nu"]), FV(inp["tau"]), FV(inp["disturbance"]), p)
    return inp, out_vec(list(eta_dot) + list(nu_dot))


def gen_theta(dr, p):
    while True:
        eta, nu = dr.eta(), dr.vec(2, away=True)
        sigma = [round(xv, 6) for xv in _float_sigma(eta, nu)]
        c, s = math.cos(eta[2]), math.sin(eta[2])
        back = [c * sigma[0] + s * sigma[1], -s * sigma[0] + c * sigma[1], sigma[2]]
        if _ok(back):
            break
    inp = {"eta": eta, "sigma": sigma}
    return inp, out_vec(M.theta(FV(eta), FV(sigma), p))


def gen_lemma1_law(dr, p):
    inp = dr.lemma1()
    inp["eta_e"], inp["sigma_e"] = dr.vec(2, away=True), dr.vec(2, away=True)
    return inp, out_vec(M.lemma1_law(F(inp["rho"]), _k(inp), FV(inp["eta_e"]), FV(inp["sigma_e"])))


def _law_inputs(dr):
    inp = tracking_state(dr)
    inp["tau_d"] = dr.vec(5)
    inp.update(dr.lemma1())
    inp.update(dr.reaching())
    return inp


def _law_args(inp):
    return ([FV(inp[k]) for k in ("eta", "nu", "eta_d", "nu_d", "z", "tau_d")],
            dict(rho=F(inp["rho"]), k=_k(inp), xi_1=F(inp["xi_1"]), xi_2=F(inp["xi_2"]),
                 alpha=F(inp["alpha"]), beta=F(inp["beta"])))


def gen_ismc(dr, p):
    inp = _law_inputs(dr)
    a, kw = _law_args(inp)
    return inp, out_vec(M.ismc(*a, p=p, **kw))


def gen_ftdo_ismc(dr, p):
    inp = _law_inputs(dr)
    inp["d_hat"] = dr.vec(5)
    a, kw = _law_args(inp)
    return inp, out_vec(M.ftdo_ismc(*a, FV(inp["d_hat"]), p=p, **kw))


def gen_ftuo_ismc(dr, p):
    inp = _law_inputs(dr)
    inp["phi_hat"] = dr.vec(5)
    a, kw = _law_args(inp)
    return inp, out_vec(M.ftuo_ismc(*a, FV(inp["phi_hat"]), p=p, **kw))


def _observer_inputs(dr, name):
    while True:
        eta_d, eta = dr.eta(), dr.eta()
        nu, nu_d = dr.vec(2, away=True), dr.vec(2, away=True)
        se = [a - b for a, b in zip(_float_sigma(eta, nu), _float_sigma(eta_d, nu_d))]
        x0 = dr.vec(2, away=True)
        aux = [round(a - b, 6) for a, b in zip(se, x0)]
        if _ok([a - b for a, b in zip(se, aux)]):
            break
    inp = {"eta": eta, "nu": nu, "eta_d": eta_d, "nu_d": nu_d, "tau": dr.vec(10), "tau_d": dr.vec(5),
           name: aux}
    return inp


def _obs_args(inp, aux, est):
    return ([FV(inp[k]) for k in ("eta", "nu", "eta_d", "nu_d", "tau", "tau_d", aux, est)]
            + [FV(inp[k]) for k in ("lambda_1", "lambda_2", "observer_beta", "gamma")])


def gen_ftdo_derivative(dr, p):
    inp = _observer_inputs(dr, "chi")
    inp["d_hat"] = dr.vec(5)
    inp.update(dr.observer())
    chi_dot, d_hat_dot, _ = M.ftdo_derivative(*_obs_args(inp, "chi", "d_hat"), p)
    return inp, {"chi_dot": out_vec(chi_dot), "d_hat_dot": out_vec(d_hat_dot)}


def gen_ftuo_derivative(dr, p):
    inp = _observer_inputs(dr, "e")
    inp["phi_hat"] = dr.vec(5)
    inp.update(dr.observer())
    e_dot, phi_hat_dot, _ = M.ftuo_derivative(*_obs_args(inp, "e", "phi_hat"), p)
    return inp, {"e_dot": out_vec(e_dot), "phi_hat_dot": out_vec(phi_hat_dot)}


def gen_lumped_disturbance(dr, p):
    inp = {"eta": dr.eta(), "nu": dr.vec(2, away=True), "disturbance": dr.vec(5)}
    return inp, out_vec(M.lumped_disturbance(FV(inp["eta"]), FV(inp["nu"]), FV(inp["disturbance"]), p))


def gen_reaching_time_bound(dr, p):
    inp = dr.reaching()
    return inp, out_float(M.reaching_time_bound(F(inp["xi_1"]), F(inp["xi_2"]), F(inp["alpha"]), F(inp["beta"])))


FUNCTIONS = [
    ("mass_matrix", gen_mass_matrix, 1),
    ("mass_matrix_inverse", gen_mass_matrix_inverse, 1),
    ("coriolis", gen_coriolis, CASES),
    ("damping", gen_damping, CASES),
    ("rotation", gen_rotation, CASES),
    ("skew", gen_skew, CASES),
    ("plant_rhs", gen_plant_rhs, CASES),
    ("theta", gen_theta, CASES),
    ("lemma1_law", gen_lemma1_law, CASES),
    ("ismc", gen_ismc, CASES),
    ("ftdo_ismc", gen_ftdo_ismc, CASES),
    ("ftuo_ismc", gen_ftuo_ismc, CASES),
    ("ftdo_derivative", gen_ftdo_derivative, CASES),
    ("ftuo_derivative", gen_ftuo_derivative, CASES),
    ("lumped_disturbance", gen_lumped_disturbance, CASES),
    ("reaching_time_bound", gen_reaching_time_bound, CASES),
]


def build():
    p = M.numeric_params()
    cases = []
    for idx, (name, gen, n) in enumerate(FUNCTIONS):
        dr = Draw(SEED + 1000 * idx)          # one stream per function: adding one leaves the others unchanged
        for _ in range(n):
            inp, out = gen(dr, p)
            cases.append({"function": name, "inputs": inp, "output": out})
    vessel = {k: float(p[k]) for k in M.PARAM_KEYS}
    return {"schema": 1, "vessel": vessel, "cases": cases}
