//! The f32 law, FTUO-ISMC (36)–(39), replaying one case of the conformance corpus: the
//! measurements and desired states the Rust f64 sampled controller was fed
//! (`ftuo-paper-section-5-3`, the gains of Section 5.3), open loop, so that
//! its τ can be held against the corpus's f64 τ (`check_f64.py`) without a
//! closed loop's divergence in between.

use asv_fixed_time_core::control::{Measurement, SampledController};
use asv_fixed_time_core::error::ParameterError;
use asv_fixed_time_core::reference::Desired;
use nalgebra::Vector3;

use crate::section_5_3_law;

include!(concat!(env!("OUT_DIR"), "/case.rs"));

fn v3(x: &[f64]) -> Vector3<f32> {
    Vector3::new(x[0] as f32, x[1] as f32, x[2] as f32)
}

/// Replays every sample of [`CASE`] (inputs rounded to f32) and hands
/// `print` the sample index and the f32 τ.
pub fn replay(mut print: impl FnMut(usize, &Vector3<f32>)) -> Result<(), ParameterError> {
    let mut controller = SampledController::new(section_5_3_law()?, 1e-3)?;
    for (k, x) in CASE.iter().enumerate() {
        let y = Measurement {
            eta: v3(&x[1..4]),
            nu: v3(&x[4..7]),
        };
        let yd = Desired::from_parts(
            v3(&x[7..10]),
            v3(&x[10..13]),
            v3(&x[13..16]),
            v3(&x[16..19]),
        );
        let tau = controller.step(x[0] as f32, &y, &yd)?;
        print(k, &tau);
    }
    Ok(())
}
