//! # asv-fixed-time-core
//!
//! The embeddable core of the reference implementation of J. Cui and
//! H. Sun, "Fixed-Time Trajectory Tracking Control of Autonomous Surface
//! Vehicle with Model Uncertainties and Disturbances", *Complexity* 2020,
//! article 3281368: `#![no_std]` with no feature to turn on, and no
//! allocation. The simulator, the bounds, the studies, scenario files and
//! the report are the root crate `asv-fixed-time`, which re-exports every
//! module of this one at the same path.
//!
//! Layers, bottom to top; each module imports only from the ones above it
//! in this table (the root crate's `tests/architecture.rs` checks it):
//!
//! | layer | module | paper |
//! |---|---|---|
//! | 0 | [`error`], [`scalar`], [`ode`] | parameter errors naming the field; ⌈x⌋^a of Lemma 1; the RK4 stepper |
//! | 1 | [`geometry`] | R(φ), S(r) of eqs. (8)–(9), σ = Rν (15), S(σ₃)σ |
//! | 2 | [`vessel`] | Section 3: M (10), C(ν) (11), D(ν) (12), plant (6)–(7), passivity (errata R5) |
//! | 3 | [`transform`] | Section 4.1: Θ (17), (19), the transformed dynamics (16) |
//! | 4 | [`reference`](mod@reference), [`disturbance`] | desired trajectory (13)–(14), Θ_d of (19), the reference model for a user's loop; d(t) of (7) and (42) |
//! | 5 | [`control`] | Section 4: Lemma 1 (2)–(3), (22)–(24), FTDO (29)–(31), FTUO (36)–(39), actuator limits, the sampled controller |
//!
//! The transcendental functions (powf, exp, ln, sin, cos, sqrt) of `f64`
//! and `f32` come from the `libm` crate in every build ([`scalar::math`]):
//! the same bits whether or not a crate of the build enables `nalgebra/std`,
//! and on every platform (`tests/corpus_bits.rs` replays the conformance
//! corpus bit for bit in both builds).
//!
//! Equation numbers are the paper's; where the printed paper is wrong the
//! code follows the reading in the repository's `docs/errata.md`, and each
//! such place cites its entry (`errata E1` … `E17` for misprints, `R1` … `R7`
//! for readings).
#![no_std]
#![warn(missing_docs)]
#![warn(clippy::missing_errors_doc)]

pub mod control;
pub mod disturbance;
pub mod error;
pub mod geometry;
pub mod ode;
pub mod reference;
pub mod scalar;
pub mod transform;
pub mod vessel;
