//! Integration tests of asv-fixed-time; one module per concern, mirroring `src/`.

mod alloc_counter;
mod common;
mod control;
mod kinematics;
mod sim;
mod vectors;
mod vessel;
