"""Beyond the paper: the quadratic Lyapunov function of the uniform observer's error system
ζ̇ = φ₁′(x₀)(A + θBC)ζ (docs/uniform_observer.md).  Checks the condition
k₁ > √(k₂+δ) − √(k₂−δ) for a common P (Shorten and Narendra), symbolically and by a seeded
numerical search over P with scipy.optimize (not using the closed form), and the finite-time
bound V̇ ≤ −cV^(1/2) that such a P gives, at seeded states.
"""
import math
import random

import numpy
import scipy.optimize
import sympy as sp

from derivations_common import matdiff, record, verdict, verdict_pos
from derivations_uniform import UNIFORM, branch, phi1, uk1, uk2, umu1, umu2


def _lmin2(m11, m12, m22):
    """Smallest eigenvalue of the symmetric 2x2 [[m11, m12], [m12, m22]] (floats)."""
    return 0.5 * (m11 + m22 - math.hypot(m11 - m22, 2 * m12))


def _neg_lyap_min(k1, a, p, q):
    """lambda_min(-(A^T P + P A)) for A = [[-k1, 1], [-a, 0]], P = [[1, p], [p, q]]."""
    return _lmin2(2 * k1 + 2 * a * p, k1 * p + a * q - 1, -2 * p)


def _cqlf_margin(z, k1, a, b):
    """min(lambda_min(-(A_1^T P + P A_1)), lambda_min(-(A_2^T P + P A_2)), lambda_min(P)), A_1 = A(a),
    A_2 = A(b): concave in (p, q) (a minimum of smallest eigenvalues of affine symmetric matrices)."""
    p, q = float(z[0]), float(z[1])
    return min(_neg_lyap_min(k1, a, p, q), _neg_lyap_min(k1, b, p, q), _lmin2(1.0, p, q))


CQLF_STARTS = [(0.1, 0.1), (10.0, 10.0), (0.1, 10.0), (10.0, 0.1)]
_CQLF_CACHE = {}


def _cqlf_search(k1, a, b):
    """The largest margin found by Nelder-Mead from CQLF_STARTS; (best, (p, q), spread of the
    optima over the starts).  P = [[1, p], [p, q]] fixes the scale of P."""
    if (k1, a, b) not in _CQLF_CACHE:
        _CQLF_CACHE[(k1, a, b)] = _cqlf_search_uncached(k1, a, b)
    return _CQLF_CACHE[(k1, a, b)]


def _cqlf_search_uncached(k1, a, b):
    found = []
    for cp, cq in CQLF_STARTS:
        p0 = -cp * k1 / (a + b)
        q0 = p0 * p0 + cq * 2 / (a + b)
        res = scipy.optimize.minimize(lambda z: -_cqlf_margin(z, k1, a, b), [p0, q0], method="Nelder-Mead",
                                      options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000, "maxfev": 8000})
        found.append((-float(res.fun), (float(res.x[0]), float(res.x[1]))))
    best = max(found, key=lambda t_: t_[0])
    return best[0], best[1], max(f_[0] for f_ in found) - min(f_[0] for f_ in found)


def _cqlf_samples(n=200, seed=20110505):
    """Seeded (k1, k2, delta) with k2 > delta > 0 and k1 = k1* (1 -+ m), k1* = sqrt(k2+delta) - sqrt(k2-delta),
    m log-uniform in [0.05, 0.8] below and [0.05, 4] above the boundary (alternating)."""
    rng = random.Random(seed)
    out = []
    for i in range(n):
        delta = 10 ** rng.uniform(-1, 1)
        k2 = delta * (1 + 10 ** rng.uniform(-1.3, 1.3))
        a, b = k2 - delta, k2 + delta
        kstar = math.sqrt(b) - math.sqrt(a)
        if i % 2:
            fac = 1 - 10 ** rng.uniform(math.log10(0.05), math.log10(0.8))
        else:
            fac = 1 + 10 ** rng.uniform(math.log10(0.05), math.log10(4))
        out.append((kstar * fac, k2, delta, kstar))
    return out


def _g3(xv):
    return f"{xv:.3g}"


def check_uniform_condition():
    # (a) symbolic
    a_, b_ = sp.symbols("a b", positive=True)

    def Amat(c):
        return sp.Matrix([[-uk1, 1], [-c, 0]])
    v_ratio = verdict(matdiff(Amat(a_) * Amat(b_).inv(), sp.diag(1, a_ / b_)), 5401)
    prod = Amat(a_) * Amat(b_)
    v_td = verdict([prod.trace() - (uk1 ** 2 - a_ - b_), prod.det() - a_ * b_], 5402)
    hurwitz = (Amat(a_).trace().is_negative and Amat(a_).det().is_positive)
    lam = sp.Symbol("lambda")
    v_char = verdict([sp.expand(prod.charpoly(lam).as_expr() - (lam ** 2 - (uk1 ** 2 - a_ - b_) * lam + a_ * b_))], 5403)
    # a = sa^2, b = sb^2 with sb > sa (b > a); K = k1^2
    sa, sb, K, h, t_ = sp.symbols("s_a s_b K h t", positive=True)
    T = K - sa ** 2 - sb ** 2
    D = sa ** 2 * sb ** 2
    disc = T ** 2 - 4 * D
    v_fac = verdict([disc - (K - (sb - sa) ** 2) * (K - (sa + sb) ** 2),
                     (T + 2 * sa * sb) - (K - (sb - sa) ** 2)], 5404)
    # K > (sb - sa)^2, i.e. K = (sb - sa)^2 + h, h > 0: the discriminant is (T - 2 sa sb) h, and
    # T - 2 sa sb < T; so T = -t < 0 gives the discriminant -(t + 2 sa sb) h < 0 (a complex pair)
    above = {K: (sb - sa) ** 2 + h}
    v_above = verdict([disc.subs(above) - (T.subs(above) - 2 * sa * sb) * h], 5405)
    disc_above = (-t_ - 2 * sa * sb) * h
    above_ok = v_above[0] == "holds" and disc_above.is_negative
    # K <= (sb - sa)^2, i.e. K = (sb - sa)^2 - h, h >= 0: T = -(2 sa sb + h) < 0, disc = h (h + 4 sa sb) >= 0
    hn = sp.Symbol("h", nonnegative=True)
    below = {K: (sb - sa) ** 2 - hn}
    T_below = sp.expand(T.subs(below))
    disc_below = sp.factor(sp.expand(disc.subs(below)))
    below_ok = (sp.expand(T_below + 2 * sa * sb + hn) == 0 and T_below.is_negative
                and sp.expand(disc_below - hn * (hn + 4 * sa * sb)) == 0 and disc_below.is_nonnegative)
    sym_ok = (all(v_[0] == "holds" for v_ in (v_ratio, v_td, v_char, v_fac)) and hurwitz and above_ok and below_ok)
    # (b) numerical, independent of the closed form: search for P = [[1, p], [p, q]] > 0 common to A(k2 -+ delta)
    samples = _cqlf_samples()
    agree = feas = infeas = 0
    min_margin_feas, max_margin_infeas, spread = math.inf, -math.inf, 0.0
    sn_agree = 0
    disagree = []
    for k1, k2, delta, kstar in samples:
        a, b = k2 - delta, k2 + delta
        best, _, spr = _cqlf_search(k1, a, b)
        spread = max(spread, spr)
        found = best > 0
        closed = k1 > math.sqrt(k2 + delta) - math.sqrt(k2 - delta)
        if found == closed:
            agree += 1
        else:
            disagree.append((k1, k2, delta, best))
        if closed:
            feas += 1
            min_margin_feas = min(min_margin_feas, best)
        else:
            infeas += 1
            max_margin_infeas = max(max_margin_infeas, best)
        # Shorten-Narendra test numerically: a negative real eigenvalue of A(a) A(b)?
        m = numpy.array([[k1 * k1 - b, -k1], [a * k1, -a]])
        ev = numpy.linalg.eigvals(m)
        neg_real = any(abs(e.imag) <= 1e-12 * abs(e) and e.real < 0 for e in ev)
        if (not neg_real) == closed:
            sn_agree += 1
    n = len(samples)
    num_ok = agree == n and sn_agree == n
    record("uniform-observer-condition", UNIFORM,
           "For |theta| <= delta a quadratic V = zeta^T P zeta with (A + theta B C)^T P + P (A + theta B C) < 0 exists iff "
           "k1 > sqrt(k2 + delta) - sqrt(k2 - delta) (k2 > delta): Shorten & Narendra's condition on A1 = A(k2 - delta), "
           "A2 = A(k2 + delta), A(c) = [[-k1, 1], [-c, 0]] (A1 A2 and A1 A2^-1 without negative real eigenvalues)",
           None, "holds" if (sym_ok and num_ok) else "fails",
           f"(a) symbolic: A(a) A(b)^-1 = diag(1, a/b): {v_ratio[0]}; trace k1^2 - a - b and det a b of A(a) A(b): {v_td[0]}; "
           f"characteristic polynomial lambda^2 - T lambda + a b: {v_char[0]}; A(a) Hurwitz for a > 0 (trace -k1, det a): {hurwitz}; "
           f"with a = s_a^2, b = s_b^2, K = k1^2: discriminant T^2 - 4ab = (K - (s_b - s_a)^2)(K - (s_a + s_b)^2) and "
           f"T + 2 s_a s_b = K - (s_b - s_a)^2: {v_fac[0]}; K = (s_b - s_a)^2 + h, h > 0: discriminant = (T - 2 s_a s_b) h "
           f"({v_above[0]}), so T = -t < 0 gives {disc_above} < 0, a complex pair (T >= 0 with det > 0 has no negative real root): {above_ok}; "
           f"K = (s_b - s_a)^2 - h, h >= 0 gives T = {T_below} < 0 and discriminant {disc_below} >= 0 (two negative real roots): "
           f"{below_ok}. (b) numerical, not using the closed form: {n} seeded (k1, k2, delta), k2 > delta > 0, k1 = k1*(1 -+ m), "
           f"m in [0.05, 0.8] below and [0.05, 4] above the boundary; Nelder-Mead from {len(CQLF_STARTS)} starts maximising "
           f"min(lambda_min(-(A_i^T P + P A_i)), i = 1, 2; lambda_min(P)) over P = [[1, p], [p, q]] (a concave function of (p, q)): "
           f"feasibility found (max > 0) agrees with the closed form on {agree}/{n} ({feas} above, {infeas} below the boundary); "
           f"smallest max found above: {_g3(min_margin_feas)}, largest below: {_g3(max_margin_infeas)}; largest spread of the "
           f"optima over the starts: {_g3(spread)}; Shorten-Narendra test by numpy eigenvalues of A1 A2 agrees on {sn_agree}/{n}"
           + (f"; DISAGREE at (k1, k2, delta, max) = {[tuple(_g3(v_) for v_ in d_) for d_ in disagree[:5]]}" if disagree else ""))


def check_uniform_finite_time():
    # V = zeta^T P zeta along zeta_dot = g (A + theta B C) zeta: V_dot = g zeta^T (A_th^T P + P A_th) zeta
    z1, z2, th, g_ = sp.symbols("zeta_1 zeta_2 theta g", real=True)
    p11, p12, p22 = sp.symbols("p_11 p_12 p_22", real=True)
    Pm = sp.Matrix([[p11, p12], [p12, p22]])
    zeta = sp.Matrix([z1, z2])
    Ath = sp.Matrix([[-uk1, 1], [-uk2 + th, 0]])
    vdot = (2 * zeta.T * Pm * (g_ * Ath * zeta))[0]
    v_lyap = verdict([vdot - g_ * (zeta.T * (Ath.T * Pm + Pm * Ath) * zeta)[0]], 5501)
    # A + theta B C = A(k2 - theta) is affine in theta: a convex combination of the vertices theta = +-delta
    dl, lmb = sp.symbols("delta lambda_c", positive=True)
    v_aff = verdict(matdiff(Ath.subs(th, (2 * lmb - 1) * dl),
                            lmb * Ath.subs(th, dl) + (1 - lmb) * Ath.subs(th, -dl)), 5502)
    # phi1'(x) >= mu1/(2|x|^(1/2)) >= mu1^2/(2|phi1(x)|) >= mu1^2/(2|zeta|), per branch
    w = sp.Symbol("w", positive=True)
    d1, d2, gaps = [], [], []
    for sgn in (1, -1):
        ph1, dph1 = branch(phi1, w, sgn)
        d1.append(dph1 - umu1 / (2 * sp.sqrt(w)) - sp.Rational(3, 2) * umu2 * sp.sqrt(w))
        d2.append(sgn * ph1 - umu1 * sp.sqrt(w) - umu2 * w ** sp.Rational(3, 2))
        gap = sp.factor(sp.simplify(umu1 / (2 * sp.sqrt(w)) - umu1 ** 2 / (2 * sgn * ph1)))
        gaps.append(gap)
    v_d1 = verdict_pos(d1, 5503)
    v_d2 = verdict_pos(d2, 5504)
    gaps_ok = all(gp.is_nonnegative for gp in gaps)
    sym_ok = all(v_[0] == "holds" for v_ in (v_lyap, v_aff, v_d1, v_d2)) and gaps_ok
    # numerical: on the feasible samples of the condition check, with the P found there,
    # V_dot <= -c V^(1/2), c = q mu1^2/(2 sqrt(lambda_max(P))), along the nonlinear error system
    rng = random.Random(5505)
    n_sys = n_states = 0
    worst_ratio, worst_theta = math.inf, math.inf
    for k1, k2, delta, kstar in _cqlf_samples()[::2][:40]:      # above the boundary
        a, b = k2 - delta, k2 + delta
        best, (p, q), _ = _cqlf_search(k1, a, b)
        if best <= 0:
            continue
        qv = min(_neg_lyap_min(k1, a, p, q), _neg_lyap_min(k1, b, p, q))
        # the vertex margin bounds lambda_min(-(A_th^T P + P A_th)) on a grid of |theta| <= delta
        grid = min(_neg_lyap_min(k1, k2 - delta * (2 * j / 20 - 1), p, q) for j in range(21))
        worst_theta = min(worst_theta, grid - qv)
        lmax = 0.5 * (1 + q + math.hypot(1 - q, 2 * p))
        mu1, mu2 = rng.uniform(0.5, 2.0), rng.uniform(0.5, 2.0)
        L = delta * mu1 * mu1 / 2
        c = qv * mu1 * mu1 / (2 * math.sqrt(lmax))
        n_sys += 1
        for _ in range(25):
            x0 = rng.choice((-1, 1)) * 10 ** rng.uniform(-4, 3)
            x1 = rng.choice((-1, 1)) * 10 ** rng.uniform(-4, 3)
            rh = rng.uniform(-L, L)
            s0, ax = math.copysign(1.0, x0), abs(x0)
            ph1 = s0 * (mu1 * math.sqrt(ax) + mu2 * ax ** 1.5)
            dph1 = mu1 / (2 * math.sqrt(ax)) + 1.5 * mu2 * math.sqrt(ax)
            ph2 = s0 * mu1 * mu1 / 2 + 2 * mu1 * mu2 * x0 + 1.5 * mu2 * mu2 * ax * x0
            zd1 = dph1 * (x1 - k1 * ph1)
            zd2 = -k2 * ph2 + rh
            V = ph1 * ph1 + 2 * p * ph1 * x1 + q * x1 * x1
            Vd = 2 * ((ph1 + p * x1) * zd1 + (p * ph1 + q * x1) * zd2)
            worst_ratio = min(worst_ratio, -Vd / (c * math.sqrt(V)))
            n_states += 1
    num_ok = worst_ratio >= 1 - 1e-9 and worst_theta >= -1e-12
    record("uniform-observer-finite-time", UNIFORM,
           "If P > 0 satisfies the condition's two vertex inequalities with margin q > 0, then V = zeta^T P zeta satisfies "
           "V_dot <= -phi1'(x0) q |zeta|^2 <= -c V^(1/2), c = q mu1^2/(2 lambda_max(P)^(1/2)), for x0 != 0 and |rho| <= L: "
           "V reaches 0 in finite time (at most 2 V(0)^(1/2)/c)",
           None, "holds" if (sym_ok and num_ok) else "fails",
           f"V_dot = phi1' zeta^T (A_th^T P + P A_th) zeta for a general symmetric P: {v_lyap[0]}; A + theta B C on |theta| <= delta "
           f"is a convex combination of the vertices (so the vertex margin q bounds it): {v_aff[0]}; "
           f"phi1'(x) = mu1/(2|x|^(1/2)) + (3/2) mu2 |x|^(1/2): {v_d1[0]}; |phi1(x)| = mu1 |x|^(1/2) + mu2 |x|^(3/2) "
           f"(so |zeta| >= |phi1| >= mu1 |x|^(1/2)): {v_d2[0]}; mu1/(2|x|^(1/2)) - mu1^2/(2|phi1(x)|) = {gaps[0]} >= 0 (w = |x|; "
           f"both branches): {gaps_ok}; numerically on {n_sys} systems above the boundary (P from the condition check, "
           f"mu1, mu2 in [0.5, 2], L = delta mu1^2/2) at {n_states} seeded states (|x0|, |x1| in [1e-4, 1e3], |rho| <= L): "
           f"min of -V_dot/(c V^(1/2)) = {_g3(worst_ratio)} >= 1; theta-grid margin minus vertex margin >= {_g3(worst_theta)}")
