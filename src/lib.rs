//! # asv-fixed-time
//!
//! Reference implementation of J. Cui and H. Sun, "Fixed-Time Trajectory
//! Tracking Control of Autonomous Surface Vehicle with Model Uncertainties and
//! Disturbances", *Complexity* 2020, article 3281368.
//!
//! Layers 0–5 are the embeddable core, the `#![no_std]`, allocation-free
//! crate `asv-fixed-time-core` (`crates/asv-fixed-time-core`), re-exported
//! here at the same paths: `asv_fixed_time::control::FtuoIsmc` is
//! `asv_fixed_time_core::control::FtuoIsmc`. Layers 6 and up are this crate;
//! the studies compute without any feature (their figures as plain
//! [`plot`] data); drawing figures needs the feature `plot` (plotters), the
//! Section 5 report `report`, the command-line tool `cli` (clap, indicatif,
//! anyhow); all are on by default.
//!
//! Layers, bottom to top; each module imports only from the ones above it
//! in this table (`tests/architecture.rs` checks it; `docs/architecture.md`
//! draws it):
//!
//! | layer | module | paper |
//! |---|---|---|
//! | 0 | [`error`], [`scalar`], [`ode`] | parameter errors naming the field; ⌈x⌋^a of Lemma 1; the RK4 stepper |
//! | 1 | [`geometry`] | R(φ), S(r) of eqs. (8)–(9), σ = Rν (15), S(σ₃)σ |
//! | 2 | [`vessel`] | Section 3: M (10), C(ν) (11), D(ν) (12), plant (6)–(7), passivity (errata R5) |
//! | 3 | [`transform`] | Section 4.1: Θ (17), (19), the transformed dynamics (16) |
//! | 4 | [`reference`](mod@reference), [`disturbance`] | desired trajectory (13)–(14), Θ_d of (19), the reference model for a user's loop; d(t) of (7) and (42) |
//! | 5 | [`control`] | Section 4: Lemma 1 (2)–(3), (22)–(24), FTDO (29)–(31), FTUO (36)–(39) |
//! | 6 | [`sim`]; [`plot`]; `page` | closed loop of (6)–(7), (13)–(14) and the controller states; RK4, DOPRI5; measurement noise; figures as data (a leaf); the HTML pages' frame, figures and charts (a leaf) |
//! | 7 | [`analysis`]: [`bounds`], [`certificate`], [`verdict`], [`analysis::metrics`] | T₀ of Lemma 2 on (27), the exact reaching time, the observer time after (30); the Lemma 1 t_f certificate; verdicts and their criteria; what is measured on a trace |
//! | 8 | [`decades`] | fixed-time claims tested over decades of initial error |
//! | 9 | [`scenario`] | Section 5 presets (errata R3), scenario files |
//! | 10 | [`report`], [`studies`] | Section 5 traces, Figures 1–17, claims-vs-measured report; beyond the paper: the uniform observer, Figure 18; the studies of `studies/*.toml` (siblings) |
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
#![warn(clippy::missing_errors_doc)]

// The embeddable core (no_std, no allocation), at today's paths.
pub use asv_fixed_time_core::{
    control, disturbance, error, geometry, ode, reference, scalar, transform, vessel,
};

// Simulation, analysis, the decade sweeps, scenario files.
pub mod analysis;
pub mod decades;
pub mod scenario;
pub mod sim;

// The analysis modules at the paths they had before the folder.
pub use analysis::{bounds, certificate, verdict};

// Figures as data (drawn with the feature `plot`), the self-contained HTML
// pages (feature `plot`), the studies beyond the paper, and the Section 5
// report (feature `report`).
#[cfg(feature = "plot")]
pub(crate) mod page;
pub mod plot;
#[cfg(feature = "report")]
pub mod report;
pub mod studies;
