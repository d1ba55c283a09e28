"""Checks of the vessel model of Cui & Sun (2020): the rotation R(φ) and skew S(r) of (8)-(9),
the mass matrix (10), the Coriolis matrix (11) against Kirchhoff's equations, the CyberShip II
damping (12) (and errata R5: D is not passive at low speed), and the transformed dynamics
(15)-(21) and (35)-(36), with the kinematics misprint 'η = σ' of (16) and (35).
"""
import sympy as sp

import model as M
from derivations_common import (DIST, ETA, ETA_D, G, MINV, NU, NU_D, P, PSUBS, R_, TAU, TAU_D, both, matdiff,
                                phi, phid, r, record, sigma_d_dot, sigma_dot_plant, u, v, verdict)


# =========================================================================== (8)-(9)
def check_rotation():
    R, S = M.rotation(phi), M.skew(r)
    vd_ = verdict(matdiff(R.T * R, sp.eye(3)) + matdiff(R * R.T, sp.eye(3)) + [R.det() - 1], 801)
    record("eq-8-rotation-orthogonal", "(8)",
           "R(phi)^T R(phi) = R R^T = I and det R = 1, so R^-1 = R^T (used as M R^-1 in (24), (31), (39))",
           None, vd_[0], vd_[1])
    # Ṙ along φ̇ = r (third row of (6))
    Rdot = sp.diff(R, phi) * r
    vd_ = verdict(matdiff(Rdot, R * S), 802)
    record("eq-8-rotation-derivative", "(8)-(9)",
           "d/dt R(phi) = R(phi) S(r) when phi_dot = r (third row of (6))",
           None, vd_[0], "R differentiated in phi times phi_dot = r; " + vd_[1])
    vd_ = verdict(matdiff(R * S, S * R) + matdiff(R.T * S * R, S) + matdiff(R * S * R.T, S), 803)
    record("eq-8-rotation-skew-commute", "(8)-(9)",
           "R S(r) = S(r) R, R^T S(r) R = S(r), R S(r) R^T = S(r)",
           None, vd_[0], vd_[1])
    w = sp.Matrix(sp.symbols("w1:4", **R_))
    vd_ = verdict(matdiff(S.T, -S) + matdiff(S * w, sp.Matrix([0, 0, r]).cross(w)), 804)
    record("eq-9-skew-structure", "(9)",
           "S(r) = -S(r)^T and S(r) w = (0,0,r) x w; S takes the scalar r = sigma_3, so S(sigma) in (17), (19), (35), (37) is read S(sigma_3)",
           None, vd_[0], vd_[1])


# =========================================================================== (10)-(12)
def check_mass():
    Mm = M.mass_matrix(P)
    asym = [e for e in (Mm - Mm.T) if e != 0]
    sol = sp.solve(asym, P["y_r_dot"], dict=True)
    ok = (sol == [{P["y_r_dot"]: P["n_v_dot"]}]
          and all(sp.simplify(e.subs(P["y_r_dot"], P["n_v_dot"])) == 0 for e in asym))
    gen = verdict([Mm[1, 2] - Mm[2, 1]], 1002,
                  samples=[{P["y_r_dot"]: sp.Rational(1, 2), P["n_v_dot"]: 0}])
    record("eq-10-mass-symmetry-condition", "(10)",
           "M = M^T iff Y_rdot = N_vdot (the printed condition 'Y_i = N_i' read as Y_rdot = N_vdot)",
           None, "holds" if ok and gen[0] == "fails" else "fails",
           f"M - M^T has the non-zero entries {asym}; SymPy solve gives {sol}; "
           f"without the condition, {gen[1]}")
    Mn = Mm.xreplace(PSUBS)
    minors = [Mn[:i, :i].det() for i in (1, 2, 3)]
    sym = Mn == Mn.T
    pd = sym and all(mi > 0 for mi in minors)
    record("eq-10-mass-positive-definite", "(10)",
           "For CyberShip II (Y_rdot = N_vdot = 0) M = M^T > 0",
           None, "holds" if pd else "fails",
           f"M = {Mn.tolist()}, symmetric: {sym}, leading principal minors {minors}")


def _kirchhoff(Ms, nu):
    """Planar Kirchhoff/Sagatun-Fossen Coriolis-centripetal force C(ν)ν of T = ½νᵀMν:
    linear part ν₂ × ∂T/∂ν₁, angular part ν₂ × ∂T/∂ν₂ + ν₁ × ∂T/∂ν₁ (ν₁ = (u,v,0), ν₂ = (0,0,r))."""
    u_, v_, r_ = nu
    Ms = (Ms + Ms.T) / 2
    mom = Ms * sp.Matrix(nu)
    p_lin = sp.Matrix([mom[0], mom[1], 0])
    h_ang = sp.Matrix([0, 0, mom[2]])
    v1, v2 = sp.Matrix([u_, v_, 0]), sp.Matrix([0, 0, r_])
    f_lin = v2.cross(p_lin)
    f_ang = v2.cross(h_ang) + v1.cross(p_lin)
    return sp.Matrix([f_lin[0], f_lin[1], f_ang[2]])


def check_coriolis():
    nu = sp.Matrix(NU)
    for variant in ("printed", "corrected"):
        C = M.coriolis(NU, P, variant)
        assert all(sp.simplify(e) == 0 for e in (C + C.T))
    C = M.coriolis(NU, P)
    skew_v = verdict(matdiff(C, -C.T) + [(nu.T * C * nu)[0]], 1101)
    record("eq-11-coriolis-skew", "(11)",
           "C(nu) = -C(nu)^T and nu^T C(nu) nu = 0 (the printed structure (11) has this for any c13, c23)",
           None, skew_v[0], skew_v[1])
    # rigid body + added mass from M (Fossen): M_RB + M_A = M of (10)
    m_, xg, iz = P["m"], P["x_g"], P["i_z"]
    M_RB = sp.Matrix([[m_, 0, 0], [0, m_, m_ * xg], [0, m_ * xg, iz]])
    M_A = -sp.Matrix([[P["x_u_dot"], 0, 0], [0, P["y_v_dot"], P["y_r_dot"]],
                      [0, P["n_v_dot"], P["n_r_dot"]]])
    assert all(e == 0 for e in sp.expand(M_RB + M_A - M.mass_matrix(P)))
    symm = {P["n_v_dot"]: P["y_r_dot"]}
    ref = (_kirchhoff(M_RB, NU) + _kirchhoff(M_A.xreplace(symm), NU))
    pr = verdict(matdiff((M.coriolis(NU, P, "printed") * nu).xreplace(symm), ref), 1102)
    co = verdict(matdiff((M.coriolis(NU, P, "corrected") * nu).xreplace(symm), ref), 1103)
    p_, c_, det = both(pr, co)
    record("eq-11-coriolis-from-mass", "(11)-(12)",
           "C(nu) nu equals the rigid-body + added-mass Coriolis-centripetal force built from "
           "M_RB + M_A = M by Kirchhoff's equations (with the symmetry Y_rdot = N_vdot of (10)); "
           "printed c13 = -m(x_g r + v) + X_udot v + Y_r r, corrected c13 = -(m - Y_vdot) v - (m x_g - Y_rdot) r",
           p_, c_, "M_RB + M_A = M of (10) checked; " + det
           + " c23 = m u - X_udot u is printed correctly (it is the same in both forms).")
    # matrix-level: the Fossen skew parametrisation from the entries of M
    Mm = M.mass_matrix(P).xreplace(symm)
    a = Mm[1, 1] * v + Mm[1, 2] * r
    Cf = sp.Matrix([[0, 0, -a], [0, 0, Mm[0, 0] * u], [a, -Mm[0, 0] * u, 0]])
    pr = verdict(matdiff(M.coriolis(NU, P, "printed").xreplace(symm), Cf), 1104)
    co = verdict(matdiff(M.coriolis(NU, P, "corrected").xreplace(symm), Cf), 1105)
    p_, c_, det = both(pr, co)
    record("eq-11-coriolis-matrix", "(11)",
           "C(nu) = [[0,0,-(m22 v + m23 r)],[0,0,m11 u],[m22 v + m23 r,-m11 u,0]] with m_ij the entries of M (10)",
           p_, c_, det)


def _hydro_force(nu):
    """CyberShip II damping force f(ν) = Σ coefficient × monomial, the monomial read off each
    coefficient's name (x_abs_u_u → |u|u, x_uuu → u³, y_abs_r_v → |r|v, ...).  D(ν)ν = −f."""
    var = dict(zip("uvr", nu))
    f = {"x": 0, "y": 0, "n": 0}
    used = []
    for key in M.PARAM_KEYS:
        axis, _, rest = key.partition("_")
        if axis not in f or key in ("x_g",) or rest.endswith("dot"):
            continue
        toks, mono, i = rest.split("_"), sp.S(1), 0
        while i < len(toks):
            if toks[i] == "abs":
                mono *= sp.Abs(var[toks[i + 1]])
                i += 2
            else:
                for ch in toks[i]:
                    mono *= var[ch]
                i += 1
        f[axis] += P[key] * mono
        used.append(f"{P[key]}*{mono}")
    return sp.Matrix([f["x"], f["y"], f["n"]]), used


def check_damping():
    nu = sp.Matrix(NU)
    fvec, used = _hydro_force(NU)
    pr = verdict(matdiff(M.damping(NU, P, "printed") * nu, -fvec), 1201)
    co = verdict(matdiff(M.damping(NU, P, "corrected") * nu, -fvec), 1202)
    p_, c_, det = both(pr, co)
    record("eq-12-damping-cybership", "(12)",
           "D(nu) nu = -(sum of the CyberShip II hydrodynamic damping terms); printed d22 = -Y_v - Y_|v|v |v| "
           "(no -Y_|r|v |r|), corrected d22 = -Y_v - Y_|v|v |v| - Y_|r|v |r|",
           p_, c_, "reference force terms " + ", ".join(used) + "; " + det)
    # errata R5: D is not positive definite at low speed
    D0 = M.damping([0, 0, 0], P).xreplace(PSUBS)
    Hs = (D0 + D0.T)[1:, 1:]
    eps = sp.Rational(1, 100)
    nu_c = [0, eps, -eps]
    q = (sp.Matrix(nu_c).T * M.damping(nu_c, P).xreplace(PSUBS) * sp.Matrix(nu_c))[0]
    record("fact-damping-not-passive", "(12), errata R5",
           "For CyberShip II, D(nu) is not positive definite at low speed: nu^T D(nu) nu < 0 for some nu",
           None, "holds" if (Hs.det() < 0 and q < 0) else "fails",
           f"D(0) = {D0.tolist()}; the (v, r) block of D(0) + D(0)^T has det {Hs.det()} < 0 "
           f"(d23 + d32 = {D0[1, 2] + D0[2, 1]}, d22 d33 = {D0[1, 1] * D0[2, 2]}); at nu = {nu_c}, "
           f"nu^T D(nu) nu = {q} = {sp.N(q, 6)}")


# =========================================================================== (15)-(21), (35)-(36)
def check_transformed():
    R = M.rotation(phi)
    sigma = R * sp.Matrix(NU)
    eta_dot, _ = M.plant_rhs(ETA, NU, TAU, DIST, P, g=G, minv=MINV)
    pr = verdict(matdiff(sp.Matrix(ETA), sigma), 1601)
    co = verdict(matdiff(eta_dot, sigma), 1602)
    p_, c_, det = both(pr, co)
    record("eq-16-kinematics", "(16)",
           "First line of (16): printed 'eta = sigma', corrected eta_dot = sigma (from (6) and sigma = R nu of (15))",
           p_, c_, det)
    sd, _ = sigma_dot_plant(ETA, NU, tau=TAU, d=DIST, g=G)
    rhs = R * MINV * sp.Matrix(TAU) + M.theta(ETA, sigma, P, g=G, simp=sp.trigsimp, minv=MINV) + sp.Matrix(DIST)
    vd_ = verdict(matdiff(sd, rhs), 1603)
    record("eq-16-17-transformed-dynamics", "(16)-(17)",
           "d/dt (R nu) along (6)-(7) equals R M^-1 tau + Theta(eta, sigma) + d with "
           "Theta = S(sigma_3) sigma - R M^-1 (C(R^T sigma) + D(R^T sigma)) R^T sigma - R M^-1 g (general g, symbolic vessel parameters)",
           None, vd_[0], "sigma_dot = (dR/dphi) phi_dot nu + R nu_dot (chain rule, phi_dot = r); " + vd_[1])
    Rd = M.rotation(phid)
    sigma_d = Rd * sp.Matrix(NU_D)
    eta_d_dot, _ = M.plant_rhs(ETA_D, NU_D, TAU_D, [0, 0, 0], P, minv=MINV)
    rhs_d = Rd * MINV * sp.Matrix(TAU_D) + M.theta(ETA_D, sigma_d, P, simp=sp.trigsimp, minv=MINV)
    vd_ = verdict(matdiff(eta_d_dot, sigma_d) + matdiff(sigma_d_dot(), rhs_d), 1801)
    record("eq-18-19-desired-dynamics", "(18)-(19)",
           "Along (13)-(14): eta_d_dot = sigma_d and sigma_d_dot = R_d M^-1 tau_d + Theta_d(eta_d, sigma_d)",
           None, vd_[0], vd_[1])
    er = M.errors(ETA, NU, ETA_D, NU_D)
    th_e = (M.theta(ETA, sigma, P, simp=sp.trigsimp, minv=MINV)
            - M.theta(ETA_D, sigma_d, P, simp=sp.trigsimp, minv=MINV))
    sd0, _ = sigma_dot_plant(ETA, NU, tau=TAU, d=DIST)
    rhs_e = R * MINV * sp.Matrix(TAU) - Rd * MINV * sp.Matrix(TAU_D) + sp.Matrix(DIST) + th_e
    vd_ = verdict(matdiff(eta_dot - eta_d_dot, er["sigma_e"]) + matdiff(sd0 - sigma_d_dot(), rhs_e), 2001)
    record("eq-20-21-error-dynamics", "(20)-(21)",
           "eta_e_dot = sigma_e and sigma_e_dot = R M^-1 tau - R_d M^-1 tau_d + d + Theta_e, "
           "Theta_e = Theta(eta, sigma) - Theta_d(eta_d, sigma_d), from (6)-(7), (13)-(14) (g = 0)",
           None, vd_[0], vd_[1])
    # (35)-(36)
    Phi = M.lumped_disturbance(ETA, NU, DIST, P, minv=MINV)
    Phi_th = M.theta(ETA, sigma, P, simp=sp.trigsimp, minv=MINV) - M.skew(sigma[2]) * sigma + sp.Matrix(DIST)
    th_d = M.theta(ETA_D, sigma_d, P, simp=sp.trigsimp, minv=MINV)
    rhs35 = (R * MINV * sp.Matrix(TAU) - Rd * MINV * sp.Matrix(TAU_D) - th_d
             + M.skew(sigma[2]) * sigma + Phi)
    vd_ = verdict(matdiff(sd0 - sigma_d_dot(), rhs35) + matdiff(Phi, Phi_th), 3501)
    record("eq-35-36-lumped-dynamics", "(35)-(36)",
           "sigma_e_dot = R M^-1 tau - R_d M^-1 tau_d - Theta_d + S(sigma_3) sigma + Phi with the lumped "
           "Phi = -R M^-1 (C + D)(R^T sigma) R^T sigma + d = Theta - S(sigma_3) sigma + d (g = 0)",
           None, vd_[0], vd_[1])
    pr = verdict(matdiff(er["eta_e"], er["sigma_e"]), 3502)
    co = verdict(matdiff(eta_dot - eta_d_dot, er["sigma_e"]), 3503)
    p_, c_, det = both(pr, co)
    record("eq-35-kinematics", "(35)",
           "First line of (35): printed 'eta_e = sigma_e', corrected eta_e_dot = sigma_e (same misprint as (16), (28))",
           p_, c_, det)
