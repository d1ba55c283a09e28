//! # asv-fixed-time
//!
//! Reference implementation of J. Cui and H. Sun, "Fixed-Time Trajectory
//! Tracking Control of Autonomous Surface Vehicle with Model Uncertainties and
//! Disturbances", *Complexity* 2020, article 3281368.
//!
//! | module | paper |
//! |---|---|
//! | [`vessel`] | Section 3: M (10), C(ν) (11), D(ν) (12), plant (6)–(7) |
//! | [`kinematics`] | eqs. (8)–(9), Section 4.1: σ = Rν (15), (16), Θ (17) |
//! | [`scalar`] | ⌈x⌋^a of Lemma 1, parameter conversion |
//! | [`error`] | parameter and run errors |
//!
//! Equation numbers are the paper's; where the printed paper is wrong the
//! code follows the reading of the project's SPEC §5, and each such place says so.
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
pub mod vessel;
