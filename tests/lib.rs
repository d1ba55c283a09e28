//! Integration tests of asv-fixed-time; one module per concern, mirroring `src/`.

mod alloc_counter;
mod common;
mod kinematics;
mod vessel;
