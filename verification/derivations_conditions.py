"""Checks of the conditions, gains and citations of Cui & Sun (2020): κ of Assumption 1 for the
disturbance (42) (errata E10), the observers' γ > 1 of (29), (37) against Section 5 (E8), the
gain in the t_1 bound after (30) (E9), the gain assignment of Section 5.1 (E12), and the
equations that the text cites (E11, E16; textual records).
"""
import sympy as sp

from derivations_common import record


# =========================================================================== observer conditions, citations, gains
def check_observer_conditions():
    t = sp.Symbol("t", real=True)
    pi = sp.pi
    dist = [9 * sp.sin(pi * t / 10 - pi / 5), 6 * sp.sin(3 * pi * t / 10 + pi / 6), 3 * sp.sin(pi * t / 5 + pi / 3)]
    omegas = [pi / 10, 3 * pi / 10, pi / 5]
    kappa = []
    for di, om in zip(dist, omegas):
        dd = sp.diff(di, t)
        amp2 = sp.simplify(dd ** 2 + (sp.diff(dd, t) / om) ** 2)   # constant = (A ω)²
        assert amp2.free_symbols == set()
        kappa.append(sp.sqrt(amp2))
    beta52 = [9, 6, 3]
    ok = all(k < b for k, b in zip(kappa, beta52))
    record("assumption-1-kappa", "Assumption 1, (42), errata E10",
           "For d(t) of (42), kappa_i = sup |d_i_dot| = [0.9 pi, 1.8 pi, 0.6 pi] and kappa_i < beta_i = [9, 6, 3] of Section 5.2",
           None, "holds" if (ok and [sp.simplify(k - e) for k, e in zip(kappa, [9 * pi / 10, 9 * pi / 5, 3 * pi / 5])] == [0, 0, 0]) else "fails",
           f"sup|d_dot| from d_dot^2 + (d_ddot/omega)^2 = const: kappa = {kappa} = {[str(sp.N(k, 6)) for k in kappa]}; "
           f"margins beta - kappa = {[str(sp.N(b - k, 6)) for k, b in zip(kappa, beta52)]}")
    g52, g53 = [sp.Rational(3, 10), sp.Rational(3, 10), sp.Rational(4, 5)], [sp.Rational(3, 10), sp.Rational(3, 10), sp.Rational(3, 5)]
    met = [bool(g > 1) for g in g52 + g53]
    record("observer-gamma-condition", "(29), (37), Section 5, errata E8",
           "The observers require gamma_i > 1; printed claim: the simulations (gamma = [0.3, 0.3, 0.8] in 5.2, "
           "[0.3, 0.3, 0.6] in 5.3) meet it; errata E8 reading: they do not, so the fixed-time observer guarantee does not formally apply",
           "holds" if all(met) else "fails", "holds" if not any(met) else "fails",
           f"gamma_i > 1 for 5.2 then 5.3: {met}; the first factor of the t_1 bound, 1/(lambda_2 (gamma-1) eps^(gamma-1)), "
           f"is then negative (at gamma = 0.3, lambda_2 = 6, eps = 1: {sp.N(1 / (6 * (sp.Rational(3, 10) - 1)), 6)})")
    # errata E9: M = α − κ, m = α + κ after (30); α must be the observer gain β_i
    alpha52 = sp.Rational(1, 2)
    M_pr = [alpha52 - k for k in kappa]
    M_co = [b - k for k, b in zip(kappa, beta52)]
    record("t1-bound-gain-reading", "after (30), errata E9",
           "In the t_1 bound, M = alpha - kappa and m = alpha + kappa need M > 0; read with the controller's alpha = 0.5 (Section 5.2) "
           "M < 0 (printed); read with alpha = the observer gain beta_i, M = beta_i - kappa_i > 0 (corrected)",
           "holds" if all(mm > 0 for mm in M_pr) else "fails", "holds" if all(mm > 0 for mm in M_co) else "fails",
           f"alpha = 1/2: M = {[str(sp.N(mm, 6)) for mm in M_pr]}; alpha = beta_i = {beta52}: M = {[str(sp.N(mm, 6)) for mm in M_co]}")
    # errata E12: Section 5.1 "k_i = k'_i = k'_i = 5"
    printed_chain = ["k_i", "k'_i", "k'_i"]
    needed = {"k_i", "k'_i", "k''_i"}
    record("sec-5-1-gain-assignment", "Section 5.1, errata E12",
           "Section 5.1 sets all Lemma 1 gains: printed 'k_i = k'_i = k'_i = 5', corrected k = k' = k'' = 5 (as in 5.2, 5.3)",
           "holds" if set(printed_chain) >= needed else "fails",
           "holds" if set(["k_i", "k'_i", "k''_i"]) >= needed else "fails",
           f"gains assigned by the printed chain {sorted(set(printed_chain))}, missing {sorted(needed - set(printed_chain))}")


# What each cited equation defines (left-hand sides in the paper).
DEFINES = {
    "(13)": {"eta_d_dot"}, "(18)": {"eta_d_dot", "sigma_d_dot"}, "(22)": {"s"}, "(25)": {"s_dot"},
    "(26)": {"V"}, "(29)": {"chi0", "chi_dot", "psi", "d_hat_dot"}, "(30)": {"chi0_dot", "chi1_dot"},
    "(37)": {"e0", "e_dot", "psi", "Phi_hat_dot"}, "(38)": {"e0_dot", "e1_dot"}, "(39)": {"tau"},
    "(40)": {"s_dot"},
}
CITATIONS = [
    ("cite-thm2-ftdo", "Theorem 2", "'with d_hat estimated by FTDO (30)'", "(30)", "(29)", "d_hat_dot", "errata E11"),
    ("cite-thm3-ftuo", "Theorem 3", "'with Phi_hat estimated by FTUO (40)'", "(40)", "(37)", "Phi_hat_dot", "errata E11"),
    ("cite-thm3-lyapunov", "proof of Theorem 3", "'the derivation of Lyapunov function (25)'", "(25)", "(26)", "V", "errata E11"),
    ("cite-after30-observer-error", "after (30)", "'observer error system (18) is fixed-time stable'", "(18)", "(30)", "chi0_dot", "errata E16"),
    ("cite-thm2-proof-surface", "proof of Theorem 2", "'The derivative of ISM surface (13)'", "(13)", "(22)", "s", "errata E16"),
    ("cite-remark4-law", "Remark 4", "'under control law (40)'", "(40)", "(39)", "tau", "errata E16"),
]


def check_citations():
    for idn, where, quote, cited, correct, needs, src in CITATIONS:
        record(idn, where,
               f"{where} cites {cited} in {quote}; the object ({needs}) is defined by {correct}",
               "holds" if needs in DEFINES[cited] else "fails", "holds" if needs in DEFINES[correct] else "fails",
               f"textual ({src}): {cited} defines {sorted(DEFINES[cited])}, {correct} defines {sorted(DEFINES[correct])}")
