//! What the paper's theorems promise, and how a measurement is judged
//! against it: the time bounds as formulas (T₀ of Lemma 2 on (27), the
//! exact reaching time of (25), the observer time after (30)), the Lemma 1
//! settling time t_f as a numerical certificate (errata E15), and the
//! verdicts with their criteria. Above the simulator, below the decade
//! sweeps, the scenarios and the report; the three files do not use each
//! other.

pub mod bounds;
pub mod certificate;
pub mod metrics;
pub mod verdict;
