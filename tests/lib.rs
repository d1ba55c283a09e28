//! Integration tests of asv-fixed-time; one module per concern, mirroring `src/`.

mod alloc_counter;
mod architecture;
mod bounds;
mod certificate;
mod claims;
mod cli;
mod common;
mod control;
mod geometry;
mod golden;
mod independent_observers;
mod lyapunov;
mod notation;
mod observer_supremum;
mod precision;
mod report;
mod scalar;
mod scenario;
mod sim;
mod sweep;
mod tmax;
mod vectors;
mod verification;
mod vessel;
