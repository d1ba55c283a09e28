"""Shared by the derivations_*.py checks of Cui & Sun (2020): the symbols, the verdict, the
record list and the plant derivatives.  It checks no equation itself.

Every verdict is computed: "holds" means SymPy reduced (lhs − rhs) to 0; "fails" means
a substitution (recorded in "detail") makes lhs − rhs non-zero (evaluated to 30 digits).
record() appends to RECORDS, which derivations.build() clears, fills and returns.

Symbols: η, ν of the plant (6)-(7), η_d, ν_d, τ_d of the desired model (13)-(14), z of the
surface (22), τ, d, g, the observer states and gains of (29), (37), Lemma 1's gains and ϱ of
(3), and ξ, α, β of (25).  Dynamics helpers: σ̇ = d/dt (R(φ)ν) along (6)-(7) and σ̇_d along
(13)-(14), which the checks of (15)-(41) differentiate along.
"""
import random

import mpmath
import sympy as sp

import model as M

mpmath.mp.dps = 30


# =========================================================================== symbols
R_ = dict(real=True)
P_ = dict(positive=True)
x, y, phi, u, v, r = sp.symbols("x y phi u v r", **R_)
xd, yd, phid, ud, vd, rd = sp.symbols("x_d y_d phi_d u_d v_d r_d", **R_)
ETA, NU, ETA_D, NU_D = [x, y, phi], [u, v, r], [xd, yd, phid], [ud, vd, rd]
Z = list(sp.symbols("z1:4", **R_))
TAU = list(sp.symbols("tau1:4", **R_))
TAU_D = list(sp.symbols("tau_d1:4", **R_))
DIST = list(sp.symbols("d1:4", **R_))
DIST_DOT = list(sp.symbols("ddot1:4", **R_))
G = list(sp.symbols("g1:4", **R_))
CHI = list(sp.symbols("chi1:4", **R_))
DHAT = list(sp.symbols("dhat1:4", **R_))
E = list(sp.symbols("e1:4", **R_))
PHIHAT = list(sp.symbols("Phihat1:4", **R_))
LAM1 = [sp.Symbol(f"lambda_1{i}", **P_) for i in (1, 2, 3)]
LAM2 = [sp.Symbol(f"lambda_2{i}", **P_) for i in (1, 2, 3)]
OBETA = list(sp.symbols("beta_o1:4", **P_))
GAMMA = list(sp.symbols("gamma1:4", **P_))
rho, alpha, beta, xi1, xi2 = sp.symbols("varrho alpha beta xi_1 xi_2", **P_)
K = {k: sp.Symbol(k, **P_) for k in M.LEMMA1_GAIN_KEYS}
P = M.symbolic_params()
PSUBS = M.param_subs()

# ranges used when a symbol is sampled for a counterexample / sanity evaluation
EXPONENT_RANGES = {alpha: (1, 9, 10), beta: (11, 30, 10), rho: (1, 9, 10)}
for _g in GAMMA:
    EXPONENT_RANGES[_g] = (11, 30, 10)


def _rand_value(sym, rng):
    if sym in PSUBS:
        return PSUBS[sym]
    if sym in EXPONENT_RANGES:
        lo, hi, den = EXPONENT_RANGES[sym]
        return sp.Rational(rng.randint(lo, hi), den)
    if sym.is_positive:
        return sp.Rational(rng.randint(4, 40), 8)
    val = 0
    while val == 0:
        val = rng.randint(-24, 24)
    return sp.Rational(val, 8)


def sample(exprs, seed, n=3, fixed=None):
    syms = set()
    for e in exprs:
        syms |= sp.sympify(e).free_symbols
    syms = sorted(syms, key=str)
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        s = {q: _rand_value(q, rng) for q in syms}
        if fixed:
            s.update(fixed)
        out.append(s)
    return out


def _fmt_subs(subs):
    keep = [k for k in sorted(subs, key=str) if k not in PSUBS or subs[k] != PSUBS[k]]
    return "{" + ", ".join(f"{k}={subs[k]}" for k in keep) + "}"


def _nval(e, subs):
    return sp.N(sp.sympify(e).xreplace(subs), 30)


def _is_zero_sym(e):
    e = sp.expand(e)
    if e == 0:
        return True
    for f in (sp.trigsimp, sp.cancel, sp.simplify):
        e = f(e)
        if e == 0:
            return True
    return False


def verdict(diffs, seed, fixed=None, n=3, samples=None):
    """diffs: expressions that vanish iff the claim holds.
    Returns (verdict, detail)."""
    diffs = [sp.sympify(d) for d in diffs]
    samples = samples if samples is not None else sample(diffs, seed, n, fixed)
    for s in samples:
        vals = [_nval(d, s) for d in diffs]
        if any(abs(complex(vv)) > 1e-20 for vv in vals):
            uses_params = any(q in PSUBS and s[q] == PSUBS[q] for q in s)
            return "fails", ("counterexample " + _fmt_subs(s)
                             + (" with CyberShip II parameters" if uses_params else "")
                             + ": lhs - rhs = [" + ", ".join(str(sp.N(vv, 6)) for vv in vals) + "]")
    for d in diffs:
        if not _is_zero_sym(d):
            raise RuntimeError("inconclusive: non-zero symbolic difference vanishes at samples: "
                               + str(d)[:400])
    return "holds", f"SymPy reduces lhs - rhs to 0 ({len(diffs)} {'entry' if len(diffs) == 1 else 'entries'})"


def pos_simplify(e):
    return sp.simplify(sp.powsimp(sp.powdenest(sp.expand_power_base(e, force=True), force=True), force=True))


def verdict_pos(diffs, seed):
    """verdict() for expressions in positive symbols, with power simplification."""
    diffs = [pos_simplify(d) for d in diffs]
    return verdict(diffs, seed)


def matdiff(A, B):
    return list(sp.Matrix(A) - sp.Matrix(B))


RECORDS = []


def record(id_, equation, statement, printed, corrected, detail):
    assert printed in (None, "holds", "fails") and corrected in ("holds", "fails")
    RECORDS.append({"id": id_, "equation": equation, "statement": statement,
                    "printed": printed, "corrected": corrected, "detail": detail})


def both(printed_v, corrected_v):
    """Combine (verdict, detail) pairs of the printed and corrected forms."""
    return (printed_v[0], corrected_v[0],
            "printed: " + printed_v[1] + ". corrected: " + corrected_v[1] + ".")


# =========================================================================== dynamics helpers
MINV = M.mass_inverse(P)
MM = M.mass_matrix(P)


def ddt(f, states, rates):
    return sum((sp.diff(f, q) * qd for q, qd in zip(states, rates)), sp.S(0))


def sigma_dot_plant(eta, nu, tau_bracket=None, tau=None, d=None, g=None):
    """σ̇ = d/dt (R(φ)ν) along (6)-(7).  The control either as a free τ or as τ = M Rᵀ X
    (tau_bracket = X); then M⁻¹τ = (M⁻¹M)RᵀX with M⁻¹M and R(M⁻¹M)Rᵀ reduced by SymPy."""
    R = M.rotation(eta[2])
    nu = sp.Matrix(nu)
    phidot = (R * nu)[2]                      # (6): φ̇ = r
    Rdot = sp.diff(R, eta[2]) * phidot
    d = sp.zeros(3, 1) if d is None else sp.Matrix(d)
    g = sp.zeros(3, 1) if g is None else sp.Matrix(g)
    drift = -MINV * (M.coriolis(nu, P) * nu + M.damping(nu, P) * nu + g)
    if tau_bracket is not None:
        PRM = (R * (MINV * MM).applyfunc(sp.cancel) * R.T).applyfunc(sp.trigsimp)
        forced = PRM * sp.Matrix(tau_bracket)
        return Rdot * nu + forced + R * drift + (R * R.T).applyfunc(sp.trigsimp) * d, PRM
    _, nu_dot = M.plant_rhs(eta, nu, tau, d, P, g=g, minv=MINV)
    return Rdot * nu + R * nu_dot, None


def sigma_d_dot():
    """σ̇_d along (13)-(14)."""
    s, _ = sigma_dot_plant(ETA_D, NU_D, tau=TAU_D)
    return s
