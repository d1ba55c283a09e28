"""Checks of Lemma 1 of Cui & Sun (2020): the bi-limit homogeneity of the law (2) with the
exponents (3), at 0 (degree κ₀ = (ϱ−1)/(2−ϱ)) and at infinity (κ_∞ = −κ₀), the exponent
relations of (3), the printed and corrected (2) and (23) (which homogeneity degrees they
contain), and (23), (28) against Lemma 1's double integrator.
"""
import sympy as sp

import model as M
from derivations_common import record, rho, verdict


# =========================================================================== Lemma 1
def _term_degrees(law, x1, x2):
    """For u(x1, x2) = sum of c ⌈x_j⌋^a terms: the homogeneity degree κ of each term in the
    bi-homogeneous scheme with weights (r1, r2) = (1, 1 + κ) of ẋ1 = x2, ẋ2 = u:
    a term in x1 needs r1 a = 1 + 2κ, a term in x2 needs r2 a = 1 + 2κ."""
    degs = {1: [], 2: []}
    for term in sp.Add.make_args(sp.expand(law)):
        for j, xj in ((1, x1), (2, x2)):
            if term.has(xj):
                base_pow = [f for f in sp.Mul.make_args(term) if f.has(xj)]
                a = None
                for f in base_pow:
                    if isinstance(f, sp.Pow) and isinstance(f.base, sp.Abs):
                        a = f.exp
                if a is None:                       # linear term c x_j
                    a = sp.Integer(1)
                kappa = (a - 1) / 2 if j == 1 else (a - 1) / (2 - a)
                degs[j].append(sp.simplify(kappa))
    return degs


def scaling_exponent(term, subs, lam):
    """term(λ^r x) / term(x) = λ^E for x, λ > 0: returns E."""
    ratio = sp.powsimp(sp.expand_power_base(term.xreplace(subs) / term, force=True), force=True)
    E = sp.simplify(sp.expand_log(sp.log(ratio), force=True) / sp.log(lam))
    assert not E.has(lam), E
    return E


def _scaling_holds(a1, a2, kappa):
    """Direct substitution: f = (x2, -k1⌈x1⌋^a1 - k2⌈x2⌋^a2) satisfies
    f_i(λ x1, λ^(1+κ) x2) = λ^(κ + r_i) f_i(x1, x2) (x1, x2, λ > 0), i.e. every term of f_i
    scales with the exponent κ + r_i, r1 = 1, r2 = 1 + κ."""
    lam, x1, x2 = sp.symbols("lambda x_1 x_2", positive=True)
    r1, r2 = sp.Integer(1), 1 + kappa
    subs = {x1: lam ** r1 * x1, x2: lam ** r2 * x2}
    f1_terms = [x2]
    f2_terms = [M.spow(x1, a1), M.spow(x2, a2)]
    ok = all(sp.simplify(scaling_exponent(t_, subs, lam) - (kappa + r1)) == 0 for t_ in f1_terms)
    ok = ok and all(sp.simplify(scaling_exponent(t_, subs, lam) - (kappa + r2)) == 0 for t_ in f2_terms)
    return ok


def check_lemma1():
    ex = M.lemma1_exponents(rho)
    tt = sp.Symbol("t", positive=True)
    on01 = {rho: tt / (1 + tt)}                     # ϱ ∈ (0, 1)
    k0 = (rho - 1) / (2 - rho)
    kinf = (1 - rho) / (2 - rho)
    h0 = _scaling_holds(ex["rho1"], ex["rho2"], k0)
    hinf = _scaling_holds(ex["rho1p"], ex["rho2p"], kinf)
    h1 = _scaling_holds(1, 1, 0)
    # negative control: the pair (ϱ₁, ϱ₂') is not homogeneous for any weight of this family
    neg = _scaling_holds(ex["rho1"], ex["rho2p"], k0)
    record("lemma1-homogeneity-zero", "(3), Lemma 1",
           "With weights r1 = 1, r2 = 1 + kappa_0 the rho_1, rho_2 terms make x1_dot = x2, x2_dot = -k1[x1]^rho_1 - k2[x2]^rho_2 "
           "homogeneous of degree kappa_0 = (rho-1)/(2-rho); the linear terms are of degree 0",
           None, "holds" if (h0 and h1 and not neg) else "fails",
           f"direct substitution (x1, x2) -> (lambda x1, lambda^(1+kappa) x2): every term of x_dot_i scales as lambda^(kappa + r_i); SymPy: rho terms {h0}, linear terms {h1}; "
           f"negative control (rho_1 with rho_2', same weights) homogeneous: {neg}")
    sign_ok = (sp.factor(sp.simplify(k0.subs(on01))).is_negative
               and sp.simplify(kinf + k0) == 0)
    record("lemma1-homogeneity-infinity", "(3), Lemma 1",
           "With weights r1 = 1, r2 = 1 + kappa_inf the rho_1', rho_2' terms are homogeneous of degree "
           "kappa_inf = (1-rho)/(2-rho) = -kappa_0 > 0 (kappa_0 < 0 for 0 < rho < 1): a bi-limit homogeneous law",
           None, "holds" if (hinf and sign_ok) else "fails",
           f"direct substitution: {hinf}; kappa_0 at rho = t/(1+t), t > 0: {sp.factor(sp.simplify(k0.subs(on01)))} "
           f"(negative), kappa_inf + kappa_0 = {sp.simplify(kinf + k0)}")
    ranges = {
        "0 < rho_1 < 1": [ex["rho1"], 1 - ex["rho1"]],
        "0 < rho_2 < 1": [ex["rho2"], 1 - ex["rho2"]],
        "rho_1' > 1": [ex["rho1p"] - 1],
        "rho_2' > 1": [ex["rho2p"] - 1],
    }
    res = {k: all(sp.factor(sp.simplify(e.subs(on01))).is_positive for e in v) for k, v in ranges.items()}
    # the exponent relations of [33]: rho_1 = rho_2/(2 - rho_2), rho_1' = rho_2'/(2 - rho_2')
    rel = [sp.simplify(ex["rho1"] - ex["rho2"] / (2 - ex["rho2"])),
           sp.simplify(ex["rho1p"] - ex["rho2p"] / (2 - ex["rho2p"]))]
    record("lemma1-exponent-relations", "(3)",
           "For 0 < rho < 1: 0 < rho_1, rho_2 < 1 < rho_1', rho_2', and rho_1 = rho_2/(2-rho_2), rho_1' = rho_2'/(2-rho_2')",
           None, "holds" if (all(res.values()) and rel == [0, 0]) else "fails",
           f"with rho = t/(1+t), t > 0: {res}; relation residues {rel}")
    # (2) and (23): printed vs corrected, which homogeneity degrees appear
    x1, x2 = sp.symbols("x_1 x_2", real=True)
    kk = {k: sp.Symbol(k, positive=True) for k in M.LEMMA1_GAIN_KEYS}
    law_pr = -(kk["k1"] * M.spow(x1, ex["rho1"]) + kk["k1_prime"] * x1 + kk["k2_double_prime"] * M.spow(x1, ex["rho1"])) \
             - (kk["k2"] * M.spow(x2, ex["rho2"]) + kk["k2_prime"] * x2 + kk["k2_double_prime"] * M.spow(x2, ex["rho2"]))
    law_co = -(kk["k1"] * M.spow(x1, ex["rho1"]) + kk["k1_prime"] * x1 + kk["k1_double_prime"] * M.spow(x1, ex["rho1p"])) \
             - (kk["k2"] * M.spow(x2, ex["rho2"]) + kk["k2_prime"] * x2 + kk["k2_double_prime"] * M.spow(x2, ex["rho2p"]))

    def analyse(law):
        degs = _term_degrees(law, x1, x2)
        d1 = sorted({sp.factor(sp.simplify(d.subs(on01))) for d in degs[1]}, key=str)
        d2 = sorted({sp.factor(sp.simplify(d.subs(on01))) for d in degs[2]}, key=str)
        positive = any(d.is_positive for d in d1) and any(d.is_positive for d in d2)
        uses_primes = law.has(ex["rho1p"]) and law.has(ex["rho2p"])
        return positive, uses_primes, d1, d2

    for eq, law_p, law_c, idn in (("(2)", law_pr, law_co, "eq-2-lemma1-law"),
                                  ("(23)", None, None, "eq-23-sliding-law")):
        if idn == "eq-23-sliding-law":
            ee, se = sp.symbols("eta_e sigma_e", real=True)
            law_p = -M.lemma1_law(rho, kk, [ee], [se], variant="printed")[0]
            law_c = -M.lemma1_law(rho, kk, [ee], [se], variant="corrected")[0]
            law_p, law_c = law_p.subs({ee: x1, se: x2}), law_c.subs({ee: x1, se: x2})
        pp, pu, pd1, pd2 = analyse(law_p)
        cp, cu, cd1, cd2 = analyse(law_c)
        record(idn, eq,
               f"{eq} as a fixed-time (bi-limit) law needs terms of positive homogeneity degree in both x1 and x2 "
               "(the rho_1', rho_2' terms); printed: k''[x1]^rho_1 and k''[x2]^rho_2 (rho_1', rho_2' of (3) unused), "
               "corrected: k1''[x1]^rho_1' and k2''[x2]^rho_2'",
               "holds" if pp else "fails", "holds" if cp else "fails",
               f"degrees kappa of the terms at rho = t/(1+t): printed x1-terms {pd1}, x2-terms {pd2} "
               f"(uses rho_1', rho_2': {pu}); corrected x1-terms {cd1}, x2-terms {cd2} (uses rho_1', rho_2': {cu})")
    # (23)-(28) consistency with Lemma 1: σ̇_e = −u_n is Lemma 1's ẋ2 = u with (2) corrected
    un = M.lemma1_law(rho, kk, [x1], [x2])[0]
    vd_ = verdict([-un - law_co], 2301)
    record("eq-23-28-lemma1-consistency", "(23), (28), (2)",
           "On s = 0, (28) sigma_e_dot = -u_n(eta_e, sigma_e) is Lemma 1's double integrator x2_dot = u with u of (2) (corrected), "
           "x1 = eta_e, x2 = sigma_e, componentwise",
           None, vd_[0], vd_[1])
