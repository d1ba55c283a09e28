//! # asv-fixed-time
//!
//! Reference implementation of J. Cui and H. Sun, "Fixed-Time Trajectory
//! Tracking Control of Autonomous Surface Vehicle with Model Uncertainties and
//! Disturbances", *Complexity* 2020, article 3281368.
//!
//! | module | paper |
//! |---|---|
//! | [`vessel`] | Section 3: M (10), C(ν) (11), D(ν) (12), plant (6)–(7), passivity (errata R5) |
//! | [`kinematics`] | eqs. (8)–(9), Section 4.1: σ = Rν (15), (16), Θ (17), (19) |
//! | [`scalar`] | ⌈x⌋^a of Lemma 1, parameter conversion |
//! | [`reference`] | desired trajectory (13)–(14), τ_d of Section 5 |
//! | [`disturbance`] | d(t) of (7) and (42), Assumption 1 |
//! | [`control`] | Section 4: Lemma 1 (2)–(3), (22)–(24), FTDO (29)–(31), FTUO (36)–(39) |
//! | [`sim`] | closed loop of (6)–(7), (13)–(14) and the controller states; RK4, DOPRI5; Lyapunov monitor (26)–(27) |
//! | [`bounds`] | T₀ of Lemma 2 on (27), Lemma 1 t_f certificate, observer time after (30) |
//! | [`verdict`] | verdicts, the report's criteria, the functions that decide them |
//! | [`fixed_time`] | fixed-time claims tested over decades of initial error |
//! | [`scenario`] | Section 5 presets (errata R3), scenario files |
//! | [`report`] | Section 5 traces, Figures 1–17, claims-vs-measured report |
//! | [`error`] | parameter errors naming the field |
//!
//! ## Example
//!
//! Track the paper's case 1 with the ISMC of eq. (24) for 10 s:
//!
//! ```
//! use asv_fixed_time::scenario::Scenario;
//! use asv_fixed_time::sim::SimConfig;
//!
//! let scenario = Scenario::preset("ismc-case1").unwrap();
//! let config = SimConfig { horizon: 10.0, ..scenario.sim };
//! let trace = scenario.run_with(&config).unwrap();
//! let last = trace.samples.last().unwrap();
//! assert!(last.eta_e.amax() < 1e-4); // η − η_d, eq. (20)
//! ```
//!
//! Equation numbers are the paper's; where the printed paper is wrong the
//! code follows the reading in `docs/errata.md` of this repository, and each such
//! place cites its entry (`errata E1` … `E17` for misprints, `R1` … `R7` for readings).
#![warn(missing_docs)]

pub mod bounds;
pub mod control;
pub mod disturbance;
pub mod error;
pub mod fixed_time;
pub mod kinematics;
pub mod reference;
pub mod report;
pub mod scalar;
pub mod scenario;
pub mod sim;
pub mod verdict;
pub mod vessel;
