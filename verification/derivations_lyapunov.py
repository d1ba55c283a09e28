"""Lyapunov and reaching-time checks of Cui & Sun (2020): V = s²/2 along (25) gives (26)-(27),
the power form of (27) and of Theorem 2's proof (errata E6, printed and corrected), (33)-(34)
along (32), (41) along (40), the vector bound of (27) for s ∈ R³; Lemma 2's T_max (5), T_0 of
Theorem 1 and the printed T_2 of Theorem 3; and the least upper bound of the reaching time of
(25) (Aldana-Lopez et al. 2019), which never exceeds T_0.
"""
import random

import mpmath
import sympy as sp

import model as M
from derivations_common import alpha, beta, record, verdict, verdict_pos, xi1, xi2


# =========================================================================== Lyapunov, Lemma 2
def _per_sign(expr_of_s):
    """Evaluate a claim at s = w > 0 and s = -w (w > 0): returns the two expressions."""
    w = sp.Symbol("w", positive=True)
    return [expr_of_s(w), expr_of_s(-w)], w


def check_lyapunov():
    s_ = sp.Symbol("s", real=True)
    chi1_, e1_ = sp.symbols("chi_1 e_1", real=True)

    def sdot(sv, pert=0):
        return pert - xi1 * M.spow(sv, alpha) - xi2 * M.spow(sv, beta)

    # (27) first line
    def vdot_diff(sv, pert=0):
        return sv * sdot(sv, pert) - (sv * pert - xi1 * sp.Abs(sv) ** (alpha + 1) - xi2 * sp.Abs(sv) ** (beta + 1))
    w = sp.Symbol("w", positive=True)
    vd_ = verdict_pos([vdot_diff(w), vdot_diff(-w)], 2701)
    record("eq-26-27-lyapunov-derivative", "(26)-(27)",
           "Per component, V = s^2/2 along (25): V_dot = s s_dot = -xi_1 |s|^(alpha+1) - xi_2 |s|^(beta+1)",
           None, vd_[0], "checked for s > 0 and s < 0; " + vd_[1])

    def power_form(e_a, c_a, e_b, c_b):
        # V_dot - (-2^c_a xi1 V^e_a - 2^c_b xi2 V^e_b), with V = s^2/2, s = ±w
        out = []
        for sv in (w, -w):
            V = sv ** 2 / 2
            out.append((-xi1 * sp.Abs(sv) ** (alpha + 1) - xi2 * sp.Abs(sv) ** (beta + 1))
                       - (-(2 ** c_a) * xi1 * V ** e_a - (2 ** c_b) * xi2 * V ** e_b))
        return out
    half = sp.Rational(1, 2)
    printed = verdict(power_form(alpha + half, alpha + half, beta + 1, beta + half), 2702)
    charitable = verdict(power_form((alpha + 1) / 2, (alpha + 1) / 2, beta + 1, (beta + 1) / 2), 2703)
    corrected = verdict_pos(power_form((alpha + 1) / 2, (alpha + 1) / 2, (beta + 1) / 2, (beta + 1) / 2), 2704)
    # Lemma 2 applicability of the printed exponent p = alpha + 1/2 at Section 5.1's alpha = 1/2
    p_printed = (alpha + half).subs(alpha, half)
    record("eq-27-lyapunov-power-form", "(27)",
           "Second line of (27): printed -2^(alpha+1/2) xi_1 V^(alpha+1/2) - 2^(beta+1/2) xi_2 V^(beta+1); "
           "corrected (errata E6) -2^((alpha+1)/2) xi_1 V^((alpha+1)/2) - 2^((beta+1)/2) xi_2 V^((beta+1)/2)",
           printed[0], corrected[0],
           "printed: " + printed[1] + f"; reading the printed 2^(alpha+1/2) as 2^((alpha+1)/2) but keeping V^(beta+1) also {charitable[0]} ({charitable[1]}); "
           f"the printed exponent p = alpha + 1/2 equals {p_printed} at the alpha = 1/2 of Section 5.1, outside Lemma 2's 0 < p < 1. "
           "corrected: " + corrected[1] + " (s > 0 and s < 0).")
    # Theorem 2's proof
    printed2 = verdict(power_form(alpha + half, alpha + half, beta + half, beta + half), 3401)
    charit2 = verdict_pos(power_form((alpha + 1) / 2, (alpha + 1) / 2, (beta + 1) / 2, (beta + 1) / 2), 3402)
    record("thm2-lyapunov-power-form", "(34), proof of Theorem 2",
           "Theorem 2's proof: (34) 'is described by' V_dot = -2^(alpha+1/2) xi_1 V^(alpha+1/2) - 2^(beta+1/2) xi_2 V^(beta+1/2) (printed); "
           "corrected as in (27) with exponents (alpha+1)/2, (beta+1)/2",
           printed2[0], charit2[0],
           "printed, literal: " + printed2[1] + "; with alpha+1/2 read as (alpha+1)/2 throughout (a lost pair of parentheses) it "
           + charit2[0] + ". It differs from the printed (27) in the last exponent (beta+1/2 vs beta+1).")
    # (33), (34), (41)
    vd33 = verdict_pos([vdot_diff(w, chi1_), vdot_diff(-w, chi1_)], 3301)
    record("eq-33-lyapunov-ftdo", "(32)-(33)",
           "Per component along (32): V_dot = s chi_1 - xi_1 |s|^(alpha+1) - xi_2 |s|^(beta+1)",
           None, vd33[0], vd33[1])
    vd34 = verdict_pos([vdot_diff(w, chi1_).subs(chi1_, 0), (w * sdot(w, chi1_)).subs(chi1_, 0)
                        - (-xi1 * w ** (alpha + 1) - xi2 * w ** (beta + 1))], 3302)
    record("eq-34-lyapunov-ftdo-converged", "(34)",
           "Once chi_1 = 0 (t > t_1), (33) becomes V_dot = -xi_1 |s|^(alpha+1) - xi_2 |s|^(beta+1)",
           None, vd34[0], vd34[1])
    vd41 = verdict_pos([vdot_diff(w, e1_), vdot_diff(-w, e1_)], 4101)
    record("eq-41-lyapunov-ftuo", "(40)-(41)",
           "Per component along (40): V_dot = s e_1 - xi_1 |s|^(alpha+1) - xi_2 |s|^(beta+1); with e_1 = 0 it is (27)",
           None, vd41[0], vd41[1])
    check_vector_bound()


def check_vector_bound():
    """errata E6, vector case: V = ½ sᵀs, n = 3."""
    n = 3
    q = (beta + 1) / 2
    ones = [sp.Integer(1)] * n
    V = sp.Rational(n, 2)
    lhs = sum(abs(si) ** (beta + 1) for si in ones)
    scal = verdict([sp.Min(0, lhs - 2 ** q * V ** q)], 2711,
                   samples=[{beta: 2}])
    # corrected: sum |s_i|^(2q) >= n^(1-q) (sum s_i^2)^q.  x -> x^q is convex (q > 1), its
    # minimum on the simplex sum x_i = 1 is at the stationary point x_i = 1/n.
    tt, xx, mu = sp.symbols("t x mu", positive=True)
    qq = 1 + tt / 2                                   # beta = 1 + t > 1
    convex = sp.simplify(sp.diff(xx ** qq, xx, 2)).is_positive
    xs = sp.symbols("x1:4", positive=True)
    L = sum(xi ** qq for xi in xs) - mu * (sum(xs) - 1)
    # stationarity: q x_i^(q-1) = mu for all i; x -> q x^(q-1) is injective so all x_i equal
    injective = sp.simplify(sp.diff(qq * xx ** (qq - 1), xx)).is_positive
    stationary = {xi: sp.Rational(1, n) for xi in xs}
    grad_ok = all(sp.simplify((sp.diff(L, xi).subs(stationary)
                               - sp.diff(L, xs[0]).subs(stationary))) == 0 for xi in xs)
    minval = sp.simplify(sum(xi ** qq for xi in xs).subs(stationary) - sp.Integer(n) ** (1 - qq))
    tight = sp.simplify((lhs - 2 ** q * sp.Integer(n) ** (1 - q) * V ** q).subs(beta, 1 + tt))
    # sampled sanity check of the corrected bound
    rng = random.Random(2712)
    worst = mpmath.inf
    for _ in range(300):
        b = mpmath.mpf(rng.uniform(1.05, 4))
        sv = [mpmath.mpf(rng.uniform(-3, 3)) for _ in range(n)]
        Vv = sum(si ** 2 for si in sv) / 2
        qv = (b + 1) / 2
        worst = min(worst, sum(abs(si) ** (b + 1) for si in sv) - 2 ** qv * n ** (1 - qv) * Vv ** qv)
    ok = convex and injective and grad_ok and minval == 0 and tight == 0 and worst >= 0
    # alpha term: x -> x^p, p = (alpha+1)/2 < 1, is concave: no factor is needed
    concave = sp.simplify(sp.diff(xx ** ((2 - tt / (1 + tt)) / 2), xx, 2)).is_negative
    record("eq-27-vector-bound", "(26)-(27), errata E6",
           "For the vector s in R^3 with V = s^T s/2: sum |s_i|^(beta+1) >= 2^((beta+1)/2) V^((beta+1)/2) (the scalar coefficient, printed reading) "
           "fails; the bound holds with the factor n^((1-beta)/2) (errata E6), or per component as in the scalar checks",
           scal[0], "holds" if ok else "fails",
           "printed: at s = (1,1,1), beta = 2: sum |s_i|^3 = 3 < 2^(3/2) (3/2)^(3/2) = 3^(3/2): " + scal[1]
           + f". corrected: x^q convex for q = (beta+1)/2 > 1: {convex}; q x^(q-1) increasing: {injective}; "
           f"Lagrange stationary point x_i = 1/3 on sum x_i = 1 (x_i = s_i^2/(2V)): {grad_ok}; minimum n^(1-q) reproduced: {minval == 0}; "
           f"equality at s = (1,1,1): {tight == 0}; min of (lhs - bound) over 300 seeded random (s, beta) samples = {mpmath.nstr(worst, 6)} >= 0. "
           f"The alpha term needs no factor (x^((alpha+1)/2) concave for 0 < alpha < 1: {concave}).")


def check_lemma2():
    a_, b_ = sp.symbols("a b", positive=True)
    wp, wq, V = sp.symbols("w_p w_q V", positive=True)
    p_, q_ = 1 - wp, 1 + wq                      # 0 < p < 1 < q
    I1 = sp.integrate(1 / (a_ * V ** p_), (V, 0, 1))
    I2 = sp.integrate(1 / (b_ * V ** q_), (V, 1, sp.oo))
    diff = sp.simplify(I1 + I2 - M.lemma2_tmax(a_, b_, p_, q_))
    # numeric: T(V0 -> oo) = ∫_0^∞ dV/(aV^p + bV^q) < T_max
    T = mpmath.quad(lambda t: 1 / (3 * t ** 0.75 + 2 * t ** 1.5), [0, 1, mpmath.inf])
    Tm = M.lemma2_tmax(3, 2, sp.Rational(3, 4), sp.Rational(3, 2))
    ok = diff == 0 and T < Tm
    record("lemma2-tmax", "(5)",
           "Lemma 2: along V_dot <= -a V^p - b V^q (0 < p < 1 < q) V reaches 0 before "
           "int_0^1 dV/(a V^p) + int_1^oo dV/(b V^q) = 1/(a(1-p)) + 1/(b(q-1)) = T_max, whatever V(0)",
           None, "holds" if ok else "fails",
           f"SymPy with p = 1 - w_p, q = 1 + w_q (w_p, w_q > 0): the two integrals equal {sp.simplify(I1)} and {sp.simplify(I2)}, sum - T_max = {diff}; "
           "the integrand bounds 1/(aV^p + bV^q) <= 1/(aV^p), 1/(bV^q) give T(V0) <= T_max for every V0; "
           f"numerically for a = 3, p = 3/4, b = 2, q = 3/2: int_0^oo dV/(aV^p + bV^q) = {mpmath.nstr(T, 8)} < T_max = {sp.N(Tm, 8)}")
    # T0 from the corrected (27)
    a27, p27 = 2 ** ((alpha + 1) / 2) * xi1, (alpha + 1) / 2
    b27, q27 = 2 ** ((beta + 1) / 2) * xi2, (beta + 1) / 2
    T0 = M.reaching_time_bound(xi1, xi2, alpha, beta)
    vd_ = verdict_pos([M.lemma2_tmax(a27, b27, p27, q27) - T0], 2721)
    ta, tb = sp.symbols("t_a t_b", positive=True)
    cond = (sp.simplify((1 - p27).subs(alpha, 1 / (1 + ta))).is_positive
            and sp.simplify(p27.subs(alpha, 1 / (1 + ta))).is_positive
            and sp.simplify((q27 - 1).subs(beta, 1 + tb)).is_positive)
    t51 = M.reaching_time_bound(sp.Integer(3), sp.Integer(3), sp.Rational(1, 2), sp.Integer(2))
    record("thm1-reaching-time-T0", "(27), Theorem 1",
           "Lemma 2 on the corrected (27) (a = 2^((alpha+1)/2) xi_1, p = (alpha+1)/2, b = 2^((beta+1)/2) xi_2, q = (beta+1)/2) gives "
           "T_0 = 1/(2^((alpha-1)/2) xi_1 (1-alpha)) + 1/(2^((beta-1)/2) xi_2 (beta-1)); the same T_1 in Theorem 2",
           None, "holds" if (vd_[0] == "holds" and cond) else "fails",
           vd_[1] + f"; 0 < p < 1 for 0 < alpha < 1 and q > 1 for beta > 1: {cond}; "
           f"Section 5.1 (xi = 3, alpha = 1/2, beta = 2): T_0 = {sp.simplify(t51)} = {sp.N(t51, 8)}. "
           "Theorem 1's inline 1/2^((alpha-1)/2) xi_1 (1-alpha) is read with the whole product in the denominator")
    printed_T2 = (1 / 2 ** ((alpha - 1) / 2)) * xi1 * (1 - alpha) + (1 / 2 ** ((beta - 1) / 2)) * xi2 * (beta - 1)
    pr = verdict([printed_T2 - M.lemma2_tmax(a27, b27, p27, q27)], 4001)
    record("thm3-reaching-time-T2", "Theorem 3",
           "Theorem 3 prints T_2 = (1/2^((alpha-1)/2)) xi_1 (1-alpha) + (1/2^((beta-1)/2)) xi_2 (beta-1) "
           "(xi and (1-alpha) outside the fraction); corrected T_2 = T_0",
           pr[0], vd_[0], "printed: " + pr[1] + ". corrected: " + vd_[1] + ".")


def check_sharp_reaching_time():
    """The least upper bound of the reaching time of (25) (Aldana-Lopez et al.
    2019, k = 1): T* = int_0^oo ds/(xi1 s^alpha + xi2 s^beta)
    = Gamma(m) Gamma(1-m) xi1^(m-1) xi2^(-m)/(beta - alpha), m = (1-alpha)/(beta-alpha)."""
    w, u = sp.symbols("w u", positive=True)
    m_ = sp.Symbol("m", positive=True)
    # 1. Exactly, for rational exponents: z = w^n (n the lcm of their
    #    denominators) makes the integrand rational, which SymPy integrates in
    #    closed form; compared with T* to 30 digits.
    exact = []
    for (p_, q_, a_, b_) in [(sp.Rational(1, 2), 2, 3, 3), (sp.Rational(1, 2), 2, 3, 2),
                             (sp.Rational(1, 3), sp.Rational(3, 2), 2, 5), (sp.Rational(1, 2), 3, 1, 4),
                             (sp.Rational(1, 10), 2, 4, 4)]:
        q_ = sp.Rational(q_)
        n = sp.ilcm(sp.fraction(p_)[1], sp.fraction(q_)[1])
        integral = sp.integrate(sp.cancel(n * w ** (n - 1) / (a_ * w ** (n * p_) + b_ * w ** (n * q_))), (w, 0, sp.oo))
        m = (1 - p_) / (q_ - p_)
        closed = sp.gamma(m) * sp.gamma(1 - m) * sp.Integer(a_) ** (m - 1) * sp.Integer(b_) ** (-m) / (q_ - p_)
        exact.append((p_, q_, a_, b_, abs(sp.N(integral - closed, 40)) < 1e-30))
    sub = ("holds" if all(e[-1] for e in exact) else "fails",
           "; ".join(f"(alpha, beta, xi_1, xi_2) = ({e[0]}, {e[1]}, {e[2]}, {e[3]}): {'equal' if e[4] else 'DIFFERENT'}" for e in exact))
    # 2. u = w^(q-p): int_0^oo dw/(w^p (1 + w^(q-p))) = (1/(q-p)) int_0^oo u^(m-1)/(1+u) du,
    #    m = (1-p)/(q-p), and SymPy's Beta integral gives pi/sin(pi m) = Gamma(m) Gamma(1-m).
    beta_int = sp.integrate(u ** (m_ - 1) / (1 + u), (u, 0, sp.oo), conds="none")
    beta_ok = sp.simplify(beta_int - sp.gamma(m_) * sp.gamma(1 - m_)) == 0 or \
        sp.simplify(sp.gammasimp(beta_int) - sp.pi / sp.sin(sp.pi * m_)) == 0
    # 3. The closed form against the integral by mpmath quadrature at seeded random
    #    gains (0 < alpha < 1 < beta), and against T0 (Lemma 2), which it never exceeds.
    rng = random.Random(2732)
    worst_rel, worst_gap = mpmath.mpf(0), mpmath.inf
    for _ in range(40):
        x1, x2 = mpmath.mpf(rng.uniform(0.2, 8)), mpmath.mpf(rng.uniform(0.2, 8))
        al, be = mpmath.mpf(rng.uniform(0.05, 0.95)), mpmath.mpf(rng.uniform(1.05, 4))
        m = (1 - al) / (be - al)
        closed = mpmath.gamma(m) * mpmath.gamma(1 - m) * x1 ** (m - 1) * x2 ** (-m) / (be - al)
        # t = v^k, k = 1/(1-alpha), removes the t^-alpha singularity at 0:
        # dt/(x1 t^alpha + x2 t^beta) = k dv/(x1 + x2 v^(k(beta-alpha))).
        k = 1 / (1 - al)
        quad = mpmath.quad(lambda v: k / (x1 + x2 * v ** (k * (be - al))), [0, 1, mpmath.inf])
        worst_rel = max(worst_rel, abs(closed / quad - 1))
        t0 = 1 / (2 ** ((al - 1) / 2) * x1 * (1 - al)) + 1 / (2 ** ((be - 1) / 2) * x2 * (be - 1))
        worst_gap = min(worst_gap, t0 - closed)
    ok = sub[0] == "holds" and beta_ok and worst_rel < mpmath.mpf("1e-12") and worst_gap > 0
    s51 = sp.Rational(1, 3)
    t51 = sp.gamma(s51) * sp.gamma(1 - s51) * 3 ** (s51 - 1) * 3 ** (-s51) / sp.Rational(3, 2)
    record("reaching-time-least-upper-bound", "(25), Lemma 2",
           "sup over s(0) of the reaching time of (25): T* = int_0^oo ds/(xi_1 s^alpha + xi_2 s^beta) "
           "= Gamma(m) Gamma(1-m) xi_1^(m-1) xi_2^(-m)/(beta - alpha), m = (1-alpha)/(beta-alpha) "
           "(Aldana-Lopez et al., Int. J. Robust Nonlinear Control 2019, k = 1); T* <= T0",
           None, "holds" if ok else "fails",
           f"the integral in closed form by SymPy (z = w^n, rational integrand) against T* to 30 digits: {sub[1]}; Beta integral int_0^oo u^(m-1)/(1+u) du = "
           f"{beta_int} = Gamma(m)Gamma(1-m): {beta_ok}; closed form vs mpmath quadrature over 40 seeded "
           f"gains: max relative difference {mpmath.nstr(worst_rel, 3)}; min T0 - T* = {mpmath.nstr(worst_gap, 6)} > 0; "
           f"Section 5.1 (xi = 3, alpha = 1/2, beta = 2): T* = {sp.simplify(t51)} = {sp.N(t51, 8)}")
