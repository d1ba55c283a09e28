//! The corpus's cases: which paths of the sampled controller each one takes.
//! Together they cover the three laws, the paper's and the uniform
//! observer, periods 0.02, 0.05 and 0.013 s, a max_substep that does not
//! divide the period, t₀ ≠ 0 (and a controller clock apart from it), saturation with and without anti-windup, a
//! rate limit, gains whose every pair differs, a law model and a reference
//! model other than CyberShip II, a non-default τ_d, a reset
//! mid-sequence, and one period of computational delay (with limits and a
//! reset too).

use asv_fixed_time::control::{
    ActuatorLimits, FixedTimeGains, ObserverGains, ReachingGains, Timing, UniformObserverGains,
};
use asv_fixed_time::reference::PeriodicThrust;
use asv_fixed_time::vessel::VesselParams;

/// The law, numbered as the C ABI's `ASV_LAW_*` and the FMU's `law`.
#[derive(Clone, Copy)]
pub enum Law {
    /// ISMC (24).
    Ismc = 0,
    /// FTDO-ISMC (29)–(31).
    FtdoIsmc = 1,
    /// FTUO-ISMC (36)–(39).
    FtuoIsmc = 2,
}

/// The observer, numbered as `ASV_OBSERVER_*`.
#[derive(Clone, Copy)]
pub enum Observer {
    /// (29)/(37) with `paper_observer`.
    Paper = 0,
    /// The uniform observer with `uniform_observer`.
    Uniform = 1,
}

/// One case: a configuration and how long it runs.
pub struct Case {
    /// The file's stem.
    pub name: &'static str,
    /// What the case is for, one line.
    pub what: &'static str,
    pub law: Law,
    pub observer: Observer,
    pub fixed_time: FixedTimeGains,
    pub reaching: ReachingGains,
    pub paper_observer: ObserverGains,
    pub uniform_observer: UniformObserverGains,
    pub max_substep: f64,
    /// The law's model (FTUO-ISMC reads only its M).
    pub model: VesselParams,
    pub limits: Option<ActuatorLimits>,
    /// The reference model's vessel (13)–(14).
    pub reference_model: VesselParams,
    pub thrust: PeriodicThrust,
    /// The start time of the reference model (and of the plant's clock).
    pub t0: f64,
    /// The controller's clock at the first sample (`reset(start)`).
    pub start: f64,
    pub eta_d0: [f64; 3],
    pub nu_d0: [f64; 3],
    pub reference_max_step: f64,
    /// The plant's start (the generator's own closed loop).
    pub eta0: [f64; 3],
    pub nu0: [f64; 3],
    pub period: f64,
    pub samples: usize,
    /// `reset(t)` before sample k.
    pub reset: Option<(usize, f64)>,
    /// When the τ computed at a sample is applied.
    pub timing: Timing,
}

const PI: f64 = core::f64::consts::PI;

/// Section 5.3's gains and start: FTUO-ISMC with the paper's observer,
/// T = 0.02 s, max_substep 1e-3, no limits (the path the bindings' old
/// single replay took).
fn section_5_3() -> Case {
    Case {
        name: "ftuo-paper-section-5-3",
        what: "FTUO-ISMC, the paper's observer and gains of 5.3, T = 0.02 s, max_substep 1e-3",
        law: Law::FtuoIsmc,
        observer: Observer::Paper,
        fixed_time: FixedTimeGains::uniform(0.3, 5.0),
        reaching: ReachingGains {
            xi_1: 4.0,
            xi_2: 4.0,
            alpha: 0.1,
            beta: 2.0,
        },
        paper_observer: ObserverGains::section_5_3(),
        // Not read with the paper's observer; the matching gains (what the
        // FMU's `observer = 1` builds) for the record.
        uniform_observer: UniformObserverGains {
            k_1: [6.0; 3],
            k_2: [18.0, 14.0, 8.0],
            mu_1: [1.0; 3],
            mu_2: [1.0; 3],
        },
        max_substep: 1e-3,
        model: VesselParams::cybership2(),
        limits: None,
        reference_model: VesselParams::cybership2(),
        thrust: PeriodicThrust::paper(),
        t0: 0.0,
        start: 0.0,
        eta_d0: [1.0, 2.0, PI / 4.0],
        nu_d0: [0.0; 3],
        reference_max_step: 1e-3,
        eta0: [2.0, 1.0, PI / 2.0],
        nu0: [0.0; 3],
        period: 0.02,
        samples: 60,
        reset: None,
        timing: Timing::Immediate,
    }
}

/// Gains whose every pair differs (k₁ ≠ k₁' ≠ …, ξ₁ ≠ ξ₂, λ₁ ≠ λ₂, the
/// axes apart), so a gain handed to the wrong slot changes τ.
fn distinct(mut c: Case) -> Case {
    c.fixed_time = FixedTimeGains {
        rho: 0.4,
        k1: 3.0,
        k1_prime: 4.0,
        k1_double_prime: 5.0,
        k2: 6.0,
        k2_prime: 7.0,
        k2_double_prime: 8.0,
    };
    c.reaching = ReachingGains {
        xi_1: 2.5,
        xi_2: 3.5,
        alpha: 0.3,
        beta: 1.7,
    };
    c.paper_observer = ObserverGains {
        lambda_1: [5.0, 6.0, 7.0],
        lambda_2: [8.0, 9.0, 10.0],
        beta: [9.5, 7.5, 4.5],
        gamma: [0.4, 0.5, 1.2],
    };
    c.uniform_observer = UniformObserverGains {
        k_1: [5.5, 6.5, 7.5],
        k_2: [19.0, 15.0, 9.0],
        mu_1: [1.1, 1.3, 0.8],
        mu_2: [0.9, 1.2, 1.4],
    };
    c
}

/// A vessel other than CyberShip II: every inertia changed (Y_ṙ = N_v̇ ≠ 0
/// keeps M symmetric), every damping coefficient scaled by `damping`.
fn other_vessel(mass: f64, damping: f64) -> VesselParams {
    let mut p = VesselParams::cybership2();
    for (name, value) in p.fields_mut() {
        match name {
            "m" | "i_z" | "x_u_dot" | "y_v_dot" | "n_r_dot" => *value *= mass,
            "x_g" => *value = 0.05,
            "y_r_dot" | "n_v_dot" => *value = -0.3,
            _ => *value *= damping,
        }
    }
    p
}

/// Every case of the corpus.
pub fn all() -> Vec<Case> {
    let base = section_5_3;
    vec![
        section_5_3(),
        Case {
            name: "ftuo-distinct-t005",
            what: "FTUO-ISMC, distinct gains, T = 0.05 s",
            period: 0.05,
            ..distinct(base())
        },
        Case {
            name: "ftdo-paper-t0013",
            what: "FTDO-ISMC, the paper's observer, 5.2's observer gains, T = 0.013 s",
            law: Law::FtdoIsmc,
            paper_observer: ObserverGains::section_5_2(),
            period: 0.013,
            ..base()
        },
        Case {
            name: "ismc-distinct-substep3ms",
            what: "ISMC, distinct gains, max_substep 3e-3 (7 sub-steps of 0.02/7 per period)",
            law: Law::Ismc,
            max_substep: 3e-3,
            ..distinct(base())
        },
        Case {
            name: "ftdo-uniform-distinct",
            what: "FTDO-ISMC, the uniform observer with distinct gains",
            law: Law::FtdoIsmc,
            observer: Observer::Uniform,
            ..distinct(base())
        },
        Case {
            name: "ftuo-uniform-matching",
            what: "FTUO-ISMC, the uniform observer with the gains matching 5.3's (the FMU's observer = 1)",
            observer: Observer::Uniform,
            ..base()
        },
        Case {
            name: "ftuo-start-3-7",
            what: "FTUO-ISMC, distinct gains, the clock and the reference model from t0 = 3.7 s",
            t0: 3.7,
            start: 3.7,
            ..distinct(base())
        },
        Case {
            name: "ftdo-clock-apart-from-reference",
            what: "FTDO-ISMC, the controller's clock from 1.5 s, the reference model from 3.7 s",
            law: Law::FtdoIsmc,
            t0: 3.7,
            start: 1.5,
            ..distinct(base())
        },
        Case {
            name: "ismc-saturation-anti-windup",
            what: "ISMC, |tau| <= [150, 200, 15] with anti-windup",
            law: Law::Ismc,
            limits: Some(ActuatorLimits {
                magnitude: [150.0, 200.0, 15.0],
                rate: [f64::INFINITY; 3],
                anti_windup: true,
            }),
            ..distinct(base())
        },
        Case {
            name: "ftdo-saturation-no-anti-windup",
            what: "FTDO-ISMC, |tau| <= [150, 200, 15] without anti-windup",
            law: Law::FtdoIsmc,
            limits: Some(ActuatorLimits {
                magnitude: [150.0, 200.0, 15.0],
                rate: [f64::INFINITY; 3],
                anti_windup: false,
            }),
            ..distinct(base())
        },
        Case {
            name: "ftuo-rate-limit",
            what: "FTUO-ISMC, |dtau/dt| <= [2000, 3000, 200] per s with anti-windup, no magnitude limit",
            limits: Some(ActuatorLimits {
                magnitude: [f64::INFINITY; 3],
                rate: [2000.0, 3000.0, 200.0],
                anti_windup: true,
            }),
            ..distinct(base())
        },
        Case {
            name: "ftdo-other-vessels-thrust",
            what: "FTDO-ISMC on a law model and a reference model that are not CyberShip II, a non-default tau_d",
            law: Law::FtdoIsmc,
            model: other_vessel(1.15, 0.85),
            reference_model: other_vessel(0.9, 1.2),
            thrust: PeriodicThrust {
                surge: 4.0,
                sway: 3.0,
                yaw: 1.5,
                angular_frequency: 0.3,
            },
            nu_d0: [0.1, -0.05, 0.02],
            reference_max_step: 2.5e-3,
            ..distinct(base())
        },
        Case {
            name: "ismc-other-vessel",
            what: "ISMC on a law model that is not CyberShip II (its M, C and D all enter (24))",
            law: Law::Ismc,
            model: other_vessel(0.8, 1.3),
            ..distinct(base())
        },
        Case {
            name: "ftuo-other-inertia",
            what: "FTUO-ISMC knowing the inertia M of a vessel that is not CyberShip II",
            model: other_vessel(1.2, 1.0),
            ..distinct(base())
        },
        Case {
            name: "ismc-thrust-reset",
            what: "ISMC on a non-default tau_d, reset mid-sequence to t0 = 10 s before sample 30",
            law: Law::Ismc,
            thrust: PeriodicThrust {
                surge: 6.0,
                sway: 1.0,
                yaw: 2.0,
                angular_frequency: 0.5,
            },
            reset: Some((30, 10.0)),
            ..distinct(base())
        },
        Case {
            name: "ftuo-reset",
            what: "FTUO-ISMC, distinct gains, reset mid-sequence to t0 = 0.25 s before sample 25",
            reset: Some((25, 0.25)),
            ..distinct(base())
        },
        Case {
            name: "ftuo-delay-section-5-3",
            what: "FTUO-ISMC of 5.3 with one period of computational delay (a Jacobi master's loop)",
            timing: Timing::OnePeriodDelay,
            ..base()
        },
        Case {
            name: "ftdo-delay-limits-t005",
            what: "FTDO-ISMC, distinct gains, one period of delay, T = 0.05 s, magnitude and rate limits with anti-windup",
            law: Law::FtdoIsmc,
            period: 0.05,
            limits: Some(ActuatorLimits {
                magnitude: [150.0, 200.0, 15.0],
                rate: [4000.0, 3000.0, 200.0],
                anti_windup: true,
            }),
            timing: Timing::OnePeriodDelay,
            ..distinct(base())
        },
        Case {
            name: "ismc-delay-reset-t0013",
            what: "ISMC, distinct gains, one period of delay, T = 0.013 s, from t0 = 3.7 s, reset to 5 s before sample 30",
            law: Law::Ismc,
            period: 0.013,
            t0: 3.7,
            start: 3.7,
            reset: Some((30, 5.0)),
            timing: Timing::OnePeriodDelay,
            ..distinct(base())
        },
    ]
}
