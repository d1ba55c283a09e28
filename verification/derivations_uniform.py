"""Beyond the paper: the uniform observer (ObserverLaw::Uniform, after Cruz-Zavala, Moreno and
Fridman 2011; docs/uniform_observer.md) put into the slots of the FTDO (29) and the FTUO (37).
Checks φ₂ = φ₁′φ₁, the error systems in the slots of (29)/(37) (printed x₀ = σ − ·, errata E7,
and corrected x₀ = σ_e − ·), the form ζ̇ = φ₁′(x₀)(A + θBC)ζ, and the bi-limit homogeneity of
the error system.  Its quadratic Lyapunov function is checked in derivations_uniform_lyapunov.py.
"""
import sympy as sp

import model as M
from derivations_common import P_, both, matdiff, pos_simplify, record, verdict, verdict_pos
from derivations_laws import observer_error_verdicts
from derivations_lemma1 import scaling_exponent


# =========================================================================== beyond: uniform observer
# The uniform observer in the slots of (29)/(37), after Cruz-Zavala, Moreno & Fridman,
# "Uniform robust exact differentiator", IEEE TAC 56(11), 2011 (docs/uniform_observer.md).
UK1 = [sp.Symbol(f"k_u1{i}", **P_) for i in (1, 2, 3)]
UK2 = [sp.Symbol(f"k_u2{i}", **P_) for i in (1, 2, 3)]
UMU1 = [sp.Symbol(f"mu_1{i}", **P_) for i in (1, 2, 3)]
UMU2 = [sp.Symbol(f"mu_2{i}", **P_) for i in (1, 2, 3)]
uk1, uk2, umu1, umu2 = sp.symbols("k_1 k_2 mu_1 mu_2", **P_)
UNIFORM = "beyond: uniform observer"


def branch(f, w, sgn):
    """(f(x), f'(x)) at x = sgn*w (w > 0, sgn = +-1), on the branch where sign(x) = sgn:
    x = sgn*w, so d/dx = sgn d/dw."""
    val = f(sgn * w)
    return val, sgn * sp.diff(val, w)


def phi1(x_):
    return M.uniform_phi1(x_, umu1, umu2)


def phi2(x_):
    return M.uniform_phi2(x_, umu1, umu2)


def check_uniform_observer():
    w = sp.Symbol("w", positive=True)
    # 1. phi2 = phi1' phi1 on each branch
    diffs = []
    for sgn in (1, -1):
        v1, d1 = branch(phi1, w, sgn)
        diffs.append(d1 * v1 - phi2(sgn * w))
    vd_ = verdict_pos(diffs, 5101)
    record("uniform-phi2-chain-rule", UNIFORM,
           "phi2(x) = phi1'(x) phi1(x) for x > 0 and for x < 0, phi1 = mu1 [x]^(1/2) + mu2 [x]^(3/2), "
           "phi2 = (mu1^2/2) sign(x) + 2 mu1 mu2 x + (3/2) mu2^2 |x| x",
           None, vd_[0], "x = w and x = -w (w > 0), d/dx = sign(x) d/dw; " + vd_[1])
    # 2. the error systems of the FTDO / FTUO structures with the uniform slots
    slots = M.uniform_slots(UK1, UK2, UMU1, UMU2)
    out = observer_error_verdicts("ftdo", slots, 5201)
    p_, c_, det = both(out["printed"], out["corrected"])
    record("uniform-observer-error-ftdo", UNIFORM + ", slots of (29)",
           "The FTDO structure (29) with psi = k1 phi1(chi0) and d_hat_dot = k2 phi2(chi0) (per axis) has the error system "
           "chi0_dot = chi_1 - k1 phi1(chi0), chi_1_dot = -k2 phi2(chi0) + d_dot, chi_1 = d - d_hat; "
           "printed chi0 = sigma - chi (errata E7), corrected chi0 = sigma_e - chi",
           p_, c_, "derivatives along the plant (6)-(7) with free tau, the desired model (13)-(14) and d as a state with rate d_dot; " + det)
    out = observer_error_verdicts("ftuo", slots, 5202)
    p_, c_, det = both(out["printed"], out["corrected"])
    record("uniform-observer-error-ftuo", UNIFORM + ", slots of (37)",
           "The FTUO structure (37) with psi = k1 phi1(e0) and Phi_hat_dot = k2 phi2(e0) (per axis) has the error system "
           "e0_dot = e_1 - k1 phi1(e0), e_1_dot = -k2 phi2(e0) + Phi_dot, e_1 = Phi - Phi_hat; "
           "printed e0 = sigma - e (errata E7), corrected e0 = sigma_e - e",
           p_, c_, "Phi of (36) from the plant; Phi_dot kept as a symbol; " + det)
    # 3. zeta = (phi1(x0), x1): zeta_dot = phi1'(x0) (A + theta B C) zeta, theta = rho/phi2(x0)
    x1_, rho_ = sp.symbols("x_1 varrho_p", real=True)
    A = sp.Matrix([[-uk1, 1], [-uk2, 0]])
    B, C = sp.Matrix([0, 1]), sp.Matrix([[1, 0]])
    diffs, bounds = [], []
    for sgn in (1, -1):
        ph1, dph1 = branch(phi1, w, sgn)
        ph2 = phi2(sgn * w)
        x0_dot = x1_ - uk1 * ph1
        x1_dot = -uk2 * ph2 + rho_
        zeta = sp.Matrix([ph1, x1_])
        zeta_dot = sp.Matrix([dph1 * x0_dot, x1_dot])
        theta_ = rho_ / ph2
        diffs += matdiff(zeta_dot, dph1 * (A + theta_ * B * C) * zeta)
        # phi2(x) sign(x) - mu1^2/2 = 2 mu1 mu2 |x| + (3/2) mu2^2 x^2
        bounds.append(sp.expand(sgn * ph2 - umu1 ** 2 / 2))
    vz = verdict_pos(diffs, 5301)
    closed = 2 * umu1 * umu2 * w + sp.Rational(3, 2) * umu2 ** 2 * w ** 2
    vb = verdict([b_ - closed for b_ in bounds], 5302)
    terms_ok = all(all(t_.is_nonnegative for t_ in sp.Add.make_args(b_)) for b_ in bounds)
    record("uniform-observer-zeta-form", UNIFORM,
           "With zeta = (phi1(x0), x1) and x0 != 0, the error system x0_dot = x1 - k1 phi1(x0), x1_dot = -k2 phi2(x0) + rho "
           "is zeta_dot = phi1'(x0) (A + theta B C) zeta, A = [[-k1, 1], [-k2, 0]], B = [0, 1]^T, C = [1, 0], theta = rho/phi2(x0); "
           "|phi2(x)| >= mu1^2/2, so |rho| <= L gives |theta| <= delta = 2L/mu1^2",
           None, "holds" if (vz[0] == "holds" and vb[0] == "holds" and terms_ok) else "fails",
           f"x0 = w and x0 = -w (w > 0): zeta_dot - phi1' (A + theta B C) zeta: {vz[1]}; phi2(x) sign(x) - mu1^2/2 "
           f"= 2 mu1 mu2 |x| + (3/2) mu2^2 x^2 on both branches: {vb[1]}; every term of it nonnegative: {terms_ok}")


def _uniform_scaling(terms, weights, kappa, lam, xs):
    """Whether every term of f_i scales as lambda^(kappa + r_i) under x_j -> lambda^(r_j) x_j (x, lambda > 0);
    also the exponents found."""
    subs = {xj: lam ** rj * xj for xj, rj in zip(xs, weights)}
    found, ok = [], True
    for i, ts in enumerate(terms):
        for t_ in ts:
            E_ = scaling_exponent(t_, subs, lam)
            found.append(E_)
            ok = ok and sp.simplify(E_ - (kappa + weights[i])) == 0
    return ok, found


def check_uniform_homogeneity():
    lam = sp.Symbol("lambda", positive=True)
    x0p, x1p = sp.symbols("x_0 x_1", positive=True)
    xs = (x0p, x1p)
    half, three2 = sp.Rational(1, 2), sp.Rational(3, 2)
    # f = (x1 - k1 phi1(x0), -k2 phi2(x0)) split into its terms (rho = 0)
    zero = [[x1p, -uk1 * umu1 * M.spow(x0p, half)], [-uk2 * umu1 ** 2 / 2 * sp.sign(x0p)]]
    inf = [[x1p, -uk1 * umu2 * M.spow(x0p, three2)], [-uk2 * three2 * umu2 ** 2 * sp.Abs(x0p) * x0p]]
    mid = [[], [-uk2 * 2 * umu1 * umu2 * x0p]]
    h0, e0 = _uniform_scaling(zero, (2, 1), -1, lam, xs)
    hi, ei = _uniform_scaling(inf, (2, 3), 1, lam, xs)
    # the cross term 2 mu1 mu2 x0: of degree 1 > -1 in the weights (2, 1), of degree -1 < 1 in (2, 3)
    _, em0 = _uniform_scaling(mid, (2, 1), -1, lam, xs)
    _, emi = _uniform_scaling(mid, (2, 3), 1, lam, xs)
    mid_ok = (sp.simplify(em0[0] - 1 - 1) == 0 and sp.simplify(emi[0] - (-1) - 3) == 0)
    # negative control: the mu1 part is not homogeneous in the weights at infinity
    neg, _ = _uniform_scaling(zero, (2, 3), 1, lam, xs)
    # the limits defining the approximations, both signs of x0: lambda^-(kappa + r_i) f_i(lambda^r x) -> f_0,i / f_inf,i
    w = sp.Symbol("w", positive=True)
    x1r = sp.Symbol("x_1", real=True)
    lim_ok = True
    for sgn in (1, -1):
        x0v = sgn * w
        f = [x1r - uk1 * phi1(x0v), -uk2 * phi2(x0v)]
        f0 = [x1r - uk1 * umu1 * M.spow(x0v, half), -uk2 * umu1 ** 2 / 2 * sp.sign(x0v)]
        fi = [x1r - uk1 * umu2 * M.spow(x0v, three2), -uk2 * three2 * umu2 ** 2 * sp.Abs(x0v) * x0v]
        for (r_, kap, fapp, point) in (((2, 1), -1, f0, 0), ((2, 3), 1, fi, sp.oo)):
            sub = {w: lam ** r_[0] * w, x1r: lam ** r_[1] * x1r}
            for i in range(2):
                scaled = sp.expand(f[i].xreplace(sub) * lam ** (-(kap + r_[i])))
                scaled = pos_simplify(scaled)
                limit = sp.limit(scaled, lam, point, "+" if point == 0 else "-")
                lim_ok = lim_ok and sp.simplify(limit - fapp[i]) == 0
    ok = h0 and hi and mid_ok and lim_ok and not neg
    record("uniform-observer-homogeneity", UNIFORM,
           "The error system x0_dot = x1 - k1 phi1(x0), x1_dot = -k2 phi2(x0) is bi-limit homogeneous: its approximation at 0 "
           "(the mu1 terms) is homogeneous of degree -1 with weights (r0, r1) = (2, 1), its approximation at infinity "
           "(the mu2 terms) of degree +1 with weights (2, 3)",
           None, "holds" if ok else "fails",
           f"direct substitution (x0, x1) -> (lambda^r0 x0, lambda^r1 x1): every term of x_dot_i scales as lambda^(kappa + r_i); "
           f"SymPy: at 0 {h0} (exponents {e0}), at infinity {hi} (exponents {ei}); the cross term 2 k2 mu1 mu2 x0 has exponent "
           f"{em0[0]} = kappa + r1 + 2 in (2, 1) and {emi[0]} = kappa + r1 - 2 in (2, 3), so it drops out of both limits: {mid_ok}; "
           f"lambda^-(kappa + r_i) f_i(lambda^r x) tends to the approximation as lambda -> 0 and as lambda -> oo, x0 > 0 and x0 < 0: "
           f"{lim_ok}; negative control (the mu1 terms with the weights and degree at infinity) homogeneous: {neg}")
