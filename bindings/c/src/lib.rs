//! # asv-fixed-time-c
//!
//! The C ABI of `asv-fixed-time-core`: the fixed-time laws of Cui & Sun
//! (2020) with their sampled controller, and the reference model, behind
//! opaque handles. The header `include/asv_fixed_time.h` is generated from
//! this crate by cbindgen (`cbindgen.toml`) and committed; CI checks it is
//! current. The `asv_*` functions carry `#[no_mangle]` only with the
//! feature `export` (on by default), so a crate that builds on this one's
//! types (the FMU) does not export them.
//!
//! | module | paper |
//! |---|---|
//! | [`controller`] | ISMC (24), FTDO-ISMC (29)–(31), FTUO-ISMC (36)–(39), sliding surface (22), actuator limits |
//! | [`reference`](mod@reference) | desired trajectory (13)–(14), Θ_d of (19); CyberShip II's parameters |
//! | [`status`] | status codes, the last error's message, the panic guard |
//!
//! Every function returns an [`AsvStatus`](status::AsvStatus); on failure
//! [`asv_last_error_message`](status::asv_last_error_message) gives the
//! message, naming the field, its value and the allowed range as the Rust
//! error does. Every body runs inside `catch_unwind`: a panic becomes
//! `ASV_PANIC`, never an unwind into C.
#![cfg_attr(not(feature = "export"), allow(dead_code, unused_imports))]
#![warn(missing_docs)]
#![warn(clippy::missing_errors_doc)]

pub mod controller;
pub mod reference;
pub mod status;
