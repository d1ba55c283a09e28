"""Closed-loop checks of Cui & Sun (2020): s = Rν − R_dν_d + z differentiated along the plant
(6)-(7) and the desired model (13)-(14) under the ISMC (24) ⇒ (25), the sliding dynamics (28),
the FTDO-ISMC (31) ⇒ (32) and the FTUO-ISMC (39) ⇒ (40); and the observer error systems
(29) ⇒ (30) and (37) ⇒ (38), printed (χ₀ = σ − χ) and corrected (χ₀ = σ_e − χ).
"""
import sympy as sp

import model as M
from derivations_common import (CHI, DHAT, DIST, DIST_DOT, E, ETA, ETA_D, GAMMA, K, LAM1, LAM2, MINV, NU, NU_D,
                                OBETA, P, PHIHAT, R_, TAU, TAU_D, Z, alpha, beta, both, matdiff, record, rho,
                                sigma_d_dot, sigma_dot_plant, verdict, xi1, xi2)


# =========================================================================== closed loops
def _closed_loop(law, d=None, **extra):
    """Returns (s, ṡ, σ̇_e, u_n) along (6)-(7), (13)-(14), ż = u_n, τ = M Rᵀ X."""
    if law == "ismc":
        X = M.ismc_bracket(ETA, NU, ETA_D, NU_D, Z, TAU_D, rho, K, xi1, xi2, alpha, beta, P,
                           simp=sp.trigsimp, minv=MINV, **extra)
    else:
        X = M.ftuo_bracket(ETA, NU, ETA_D, NU_D, Z, TAU_D, PHIHAT, rho, K, xi1, xi2, alpha, beta, P,
                           simp=sp.trigsimp, minv=MINV, **extra)
    sd, PRM = sigma_dot_plant(ETA, NU, tau_bracket=X, d=d)
    assert PRM == sp.eye(3)
    er = M.errors(ETA, NU, ETA_D, NU_D)
    un = M.lemma1_law(rho, K, er["eta_e"], er["sigma_e"])
    s = er["sigma_e"] + sp.Matrix(Z)
    sigma_e_dot = sd - sigma_d_dot()
    return s, sigma_e_dot + un, sigma_e_dot, un, er


def check_reaching_laws():
    note = ("s = R nu - R_d nu_d + z differentiated along the plant (6)-(7) (exact C, D, symbolic parameters) "
            "and (13)-(14), z_dot = u_n of (23); M^-1 tau = (M^-1 M) R^T X and R (M^-1 M) R^T reduced to I by SymPy; ")
    s, sdot, sed, un, er = _closed_loop("ismc")
    reach = M.reaching(s, xi1, xi2, alpha, beta)
    vd_ = verdict(matdiff(sdot, -reach), 2501)
    _, sdot_d, _, _, _ = _closed_loop("ismc", d=DIST)
    vdd = verdict(matdiff(sdot_d, sp.Matrix(DIST) - reach), 2502)
    record("eq-25-ismc-reaching", "(22)-(25)",
           "Under the ISMC (24) with the exact model and d = 0: s_dot = sigma_e_dot + u_n = -xi_1 [s]^alpha - xi_2 [s]^beta",
           None, vd_[0], note + vd_[1] + f"; with a disturbance d the same law gives s_dot = d - xi_1 [s]^alpha - xi_2 [s]^beta ({vdd[0]})")
    # (28): the sliding phase
    on_s = {Z[i]: -er["sigma_e"][i] for i in range(3)}
    vd28 = verdict(matdiff(sed.xreplace(on_s), -un), 2801)
    eta_dot, _ = M.plant_rhs(ETA, NU, TAU, DIST, P, minv=MINV)
    eta_d_dot, _ = M.plant_rhs(ETA_D, NU_D, TAU_D, [0, 0, 0], P, minv=MINV)
    pr = verdict(matdiff(er["eta_e"], er["sigma_e"]), 2802)
    co = verdict(matdiff(eta_dot - eta_d_dot, er["sigma_e"]), 2803)
    record("eq-28-sliding-dynamics", "(28)",
           "On s = 0 the error system is eta_e_dot = sigma_e, sigma_e_dot = -u_n(eta_e, sigma_e); printed first line 'eta_e = sigma_e'",
           pr[0], "holds" if (co[0] == "holds" and vd28[0] == "holds") else "fails",
           "printed: " + pr[1] + ". corrected: eta_e_dot = sigma_e: " + co[1]
           + "; sigma_e_dot under (24) with z = -sigma_e (s = 0) equals -u_n: " + vd28[1] + ".")
    # (31)-(32)
    s, sdot, _, _, _ = _closed_loop("ismc", d=DIST, d_hat=DHAT)
    chi1 = sp.Matrix(DIST) - sp.Matrix(DHAT)
    vd_ = verdict(matdiff(sdot, chi1 - M.reaching(s, xi1, xi2, alpha, beta)), 3201)
    record("eq-31-32-ftdo-ismc-reaching", "(31)-(32)",
           "Under the FTDO-ISMC (31) with disturbance d: s_dot = chi_1 - xi_1 [s]^alpha - xi_2 [s]^beta, chi_1 = d - d_hat",
           None, vd_[0], note + vd_[1])
    # (39)-(40)
    Phi = M.lumped_disturbance(ETA, NU, DIST, P, minv=MINV)
    e1 = Phi - sp.Matrix(PHIHAT)
    s, sdot_c, _, _, _ = _closed_loop("ftuo", d=DIST, variant="completed")
    _, sdot_p, _, _, _ = _closed_loop("ftuo", d=DIST, variant="printed")
    target = e1 - M.reaching(s, xi1, xi2, alpha, beta)
    pr = verdict(matdiff(sdot_p, target), 3901)
    co = verdict(matdiff(sdot_c, target), 3902)
    p_, c_, det = both(pr, co)
    record("eq-39-40-ftuo-ismc-reaching", "(39)-(40)",
           "Under the FTUO-ISMC (39) the plant (with its C, D and d unknown to the law) gives (40): "
           "s_dot = e_1 - xi_1 [s]^alpha - xi_2 [s]^beta, e_1 = Phi - Phi_hat; printed (39) "
           "tau = M R^T (R_d M^-1 tau_d + Theta_d - S(sigma_3) sigma), completed adds -Phi_hat - u_n - xi_1 [s]^alpha - xi_2 [s]^beta",
           p_, c_, note + det)


def observer_error_verdicts(kind, slots, seed):
    """(printed, corrected) verdicts of: the observer `kind` ("ftdo" (29) or "ftuo" (37)) with
    the law `slots` = (correction, rate) has the error system x0_dot = x1 - correction(x0),
    x1_dot = -rate(x0) + rho, with x1 = d - d_hat, rho = d_dot (FTDO) or x1 = Phi - Phi_hat,
    rho = Phi_dot (FTUO); printed x0 = sigma - (observer state), corrected sigma_e - (state)."""
    correction, rate = slots
    sd, _ = sigma_dot_plant(ETA, NU, tau=TAU, d=DIST)
    sigma_e_dot = sd - sigma_d_dot()
    if kind == "ftdo":
        x1, rho_ = sp.Matrix(DIST) - sp.Matrix(DHAT), sp.Matrix(DIST_DOT)
    else:
        x1 = M.lumped_disturbance(ETA, NU, DIST, P, minv=MINV) - sp.Matrix(PHIHAT)
        rho_ = sp.Matrix(sp.symbols("Phidot1:4", **R_))
    out = {}
    for variant in ("printed", "corrected"):
        if kind == "ftdo":
            state_dot, est_dot, x0 = M.ftdo_with_slots(ETA, NU, ETA_D, NU_D, TAU, TAU_D, CHI, DHAT, slots, P,
                                                       variant=variant, simp=sp.trigsimp, minv=MINV)
        else:
            state_dot, est_dot, x0 = M.ftuo_with_slots(ETA, NU, ETA_D, NU_D, TAU, TAU_D, E, PHIHAT, slots, P,
                                                       variant=variant, simp=sp.trigsimp, minv=MINV)
        x0_dot = (sigma_e_dot if variant == "corrected" else sd) - state_dot
        x1_dot = rho_ - est_dot
        target1 = rho_ - rate(x0)
        out[variant] = verdict(matdiff(x0_dot, x1 - correction(x0)) + matdiff(x1_dot, target1), seed)
    return out


def check_observers():
    paper = M.paper_slots(LAM1, LAM2, OBETA, GAMMA)
    out = observer_error_verdicts("ftdo", paper, 2901)
    p_, c_, det = both(out["printed"], out["corrected"])
    record("eq-29-observer-error", "(29)-(30)",
           "The FTDO (29) has the error dynamics (30): chi0_dot = chi_1 - psi(chi0), chi_1_dot = -beta sign(chi0) + d_dot, "
           "chi_1 = d - d_hat; printed chi0 = sigma - chi, corrected chi0 = sigma_e - chi",
           p_, c_, "derivatives along the plant (6)-(7) with free tau, the desired model (13)-(14) and d as a state with rate d_dot; " + det)
    out = observer_error_verdicts("ftuo", paper, 3801)
    p_, c_, det = both(out["printed"], out["corrected"])
    record("eq-37-38-observer-error", "(37)-(38)",
           "The FTUO (37) has the error dynamics (38): e0_dot = e_1 - psi(e0), e_1_dot = -beta sign(e0) + Phi_dot, "
           "e_1 = Phi - Phi_hat; printed e0 = sigma - e, corrected e0 = sigma_e - e",
           p_, c_, "Phi of (36) from the plant; Phi_dot kept as a symbol (Assumption 2); " + det)
