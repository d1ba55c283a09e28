//! The controller FMU's variables: value references, names, causality,
//! variability, units and start values, one table that both the instance
//! and `modelDescription.xml` read. Defaults are Section 5.3's FTUO-ISMC.

use crate::variable::{integer, real, vector, Type, Variable};

/// η (inputs, continuous): value references 0–2.
pub const ETA: u32 = 0;
/// ν: 3–5.
pub const NU: u32 = 3;
/// η_d (used when `own_reference` is false): 6–8.
pub const ETA_D: u32 = 6;
/// ν_d: 9–11.
pub const NU_D: u32 = 9;
/// τ_d, the thrust driving the desired trajectory (13)–(14): 12–14.
pub const TAU_D: u32 = 12;
/// τ (outputs, discrete: held over each period): 100–102.
pub const TAU: u32 = 100;
/// The sliding surface s of (22) at the sample: 103–105.
pub const S: u32 = 103;
/// The η_d the law used (the reference model's, or the input): 106–108.
pub const ETA_D_USED: u32 = 106;
/// The ν_d the law used: 109–111.
pub const NU_D_USED: u32 = 109;
/// The sampling period T (s), parameter: 200. Each doStep must be one period.
pub const PERIOD: u32 = 200;
/// The largest RK4 sub-step of the law's state (s): 201.
pub const MAX_SUBSTEP: u32 = 201;
/// ϱ, k₁, k₁', k₁'', k₂, k₂', k₂'' of Lemma 1: 202–208.
pub const FIXED_TIME: u32 = 202;
/// ξ₁, ξ₂, α, β of (24): 209–212.
pub const REACHING: u32 = 209;
/// λ₁, λ₂, β, γ of (29)/(37), three each: 213–224.
pub const OBSERVER: u32 = 213;
/// η_d(0), ν_d(0) of the FMU's own reference model: 225–230.
pub const REFERENCE_START: u32 = 225;
/// The law, Integer parameter: 300 (0 ISMC, 1 FTDO-ISMC, 2 FTUO-ISMC).
pub const LAW: u32 = 300;
/// The observer, Integer parameter: 301 (0 the paper's, 1 uniform with matching gains).
pub const OBSERVER_KIND: u32 = 301;
/// When τ reaches the output, Integer parameter: 302 (0 direct
/// feedthrough, 1 one period of delay; as `ASV_TIMING_*`).
pub const TIMING: u32 = 302;
/// Whether the FMU runs its own reference model (13)–(14) from
/// `eta_d0`, `nu_d0` under the paper's τ_d (true), or reads η_d, ν_d, τ_d
/// as inputs (false); Boolean parameter 400.
pub const OWN_REFERENCE: u32 = 400;

/// Every variable, in value-reference order.
pub fn variables() -> Vec<Variable> {
    const POSE: [&str; 3] = ["m", "m", "rad"];
    const VELOCITY: [&str; 3] = ["m/s", "m/s", "rad/s"];
    const FORCE: [&str; 3] = ["N", "N", "N.m"];
    const SURFACE: [&str; 3] = ["m/s", "m/s", "rad/s"];
    let input = ("input", "continuous");
    let output = ("output", "discrete");
    let fixed = ("parameter", "fixed");
    let mut v = Vec::new();
    vector(
        &mut v,
        "eta",
        ETA,
        input,
        POSE,
        Some([0.0; 3]),
        "measured pose eta = [x, y, phi] (6)",
    );
    vector(
        &mut v,
        "nu",
        NU,
        input,
        VELOCITY,
        Some([0.0; 3]),
        "measured velocity nu = [u, v, r] (7)",
    );
    vector(
        &mut v,
        "eta_d",
        ETA_D,
        input,
        POSE,
        Some([0.0; 3]),
        "desired pose eta_d (13), read when own_reference = false",
    );
    vector(
        &mut v,
        "nu_d",
        NU_D,
        input,
        VELOCITY,
        Some([0.0; 3]),
        "desired velocity nu_d (14), read when own_reference = false",
    );
    vector(
        &mut v,
        "tau_d",
        TAU_D,
        input,
        FORCE,
        Some([0.0; 3]),
        "desired thrust tau_d of (13)-(14), read when own_reference = false",
    );
    vector(
        &mut v,
        "tau",
        TAU,
        output,
        FORCE,
        None,
        "thrust tau of the law, held over the period",
    );
    vector(
        &mut v,
        "s",
        S,
        output,
        SURFACE,
        None,
        "sliding surface s of (22) at the sample",
    );
    vector(
        &mut v,
        "eta_d_used",
        ETA_D_USED,
        output,
        POSE,
        None,
        "the desired pose the law used",
    );
    vector(
        &mut v,
        "nu_d_used",
        NU_D_USED,
        output,
        VELOCITY,
        None,
        "the desired velocity the law used",
    );
    v.push(real(
        "period",
        PERIOD,
        "s",
        0.02,
        "sampling period T; each doStep is one period",
    ));
    v.push(real(
        "max_substep",
        MAX_SUBSTEP,
        "s",
        1e-3,
        "largest RK4 sub-step of the law's state",
    ));
    let names = [
        "rho",
        "k1",
        "k1_prime",
        "k1_double_prime",
        "k2",
        "k2_prime",
        "k2_double_prime",
    ];
    for (i, n) in names.iter().enumerate() {
        let start = if i == 0 { 0.3 } else { 5.0 };
        v.push(real(
            n,
            FIXED_TIME + i as u32,
            "1",
            start,
            "Lemma 1 gain of (2)-(3), (23)",
        ));
    }
    for (i, (n, start)) in [("xi_1", 4.0), ("xi_2", 4.0), ("alpha", 0.1), ("beta", 2.0)]
        .iter()
        .enumerate()
    {
        v.push(real(
            n,
            REACHING + i as u32,
            "1",
            *start,
            "reaching-law gain of (24)",
        ));
    }
    let observer = [
        ("lambda_1", [6.0; 3]),
        ("lambda_2", [6.0; 3]),
        ("observer_beta", [9.0, 7.0, 4.0]),
        ("gamma", [0.3, 0.3, 0.6]),
    ];
    for (k, (n, start)) in observer.iter().enumerate() {
        vector(
            &mut v,
            n,
            OBSERVER + 3 * k as u32,
            fixed,
            ["1"; 3],
            Some(*start),
            "observer gain of (29)/(37)",
        );
    }
    let pi = core::f64::consts::PI;
    vector(
        &mut v,
        "eta_d0",
        REFERENCE_START,
        fixed,
        POSE,
        Some([1.0, 2.0, pi / 4.0]),
        "eta_d(0) of the own reference model",
    );
    vector(
        &mut v,
        "nu_d0",
        REFERENCE_START + 3,
        fixed,
        VELOCITY,
        Some([0.0; 3]),
        "nu_d(0) of the own reference model",
    );
    v.push(integer(
        "law",
        LAW,
        2.0,
        (0, 2),
        "0 ISMC (24), 1 FTDO-ISMC (29)-(31), 2 FTUO-ISMC (36)-(39)",
    ));
    v.push(integer(
        "observer",
        OBSERVER_KIND,
        0.0,
        (0, 1),
        "0 the paper's observer, 1 the uniform observer with matching gains",
    ));
    v.push(integer(
        "timing",
        TIMING,
        1.0,
        (0, 1),
        "1: tau computed at a communication point is output after that step and applied over the next period (one period of delay, right under any master, libcosim's Jacobi among them); 0: tau of the inputs set at a point is output before its step (direct feedthrough, for a Gauss-Seidel master that sets, gets, then steps)",
    ));
    v.push(Variable {
        name: "own_reference".into(),
        vr: OWN_REFERENCE,
        kind: Type::Boolean,
        causality: "parameter",
        variability: "fixed",
        unit: None,
        start: Some(1.0),
        range: None,
        description: "run the FMU's own reference model (13)-(14) under the paper's tau_d".into(),
    });
    v
}
