//! Shared strategies and comparison helpers.

use asv_fixed_time::control::{FixedTimeGains, FixedTimeLaw, ReachingGains, ReachingLaw};
use asv_fixed_time::report::TraceRow;
use asv_fixed_time::scenario::Scenario;
use asv_fixed_time::sim::SimConfig;
use nalgebra::{SMatrix, Vector3};
use proptest::prelude::*;

/// A value of magnitude in [0.05, 3] with either sign: velocities and errors
/// are kept this far from 0, where |·|, sign and fractional powers have no
/// derivative (the Jacobian checks are only claimed away from those points).
pub fn away_from_zero() -> impl Strategy<Value = f64> {
    (0.05_f64..3.0, any::<bool>()).prop_map(|(m, neg)| if neg { -m } else { m })
}

/// A body-frame velocity with every component away from zero.
pub fn velocity() -> impl Strategy<Value = Vector3<f64>> {
    (away_from_zero(), away_from_zero(), away_from_zero())
        .prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// Any moderate vector (positions, thrusts, disturbances).
pub fn vector(bound: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-bound..bound, -bound..bound, -bound..bound).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// A heading angle in (−2π, 2π).
pub fn angle() -> impl Strategy<Value = f64> {
    -std::f64::consts::TAU..std::f64::consts::TAU
}

/// Asserts that two matrices agree entry by entry to `rel` relative to the
/// larger of the entry and the matrix's largest entry (so an entry that is a
/// cancellation of large terms is judged at the matrix's scale).
pub fn assert_matrix_close<const R: usize, const C: usize>(
    what: &str,
    explicit: &SMatrix<f64, R, C>,
    reference: &SMatrix<f64, R, C>,
    rel: f64,
) {
    let scale = reference.amax().max(1e-300);
    for i in 0..R {
        for j in 0..C {
            let (a, b) = (explicit[(i, j)], reference[(i, j)]);
            let tol = rel * scale.max(b.abs());
            assert!(
                (a - b).abs() <= tol,
                "{what}: entry ({i},{j}) explicit {a:e} vs reference {b:e} (|diff| {:e} > {tol:e})\nexplicit = {explicit}\nreference = {reference}",
                (a - b).abs()
            );
        }
    }
}

/// Central finite-difference Jacobian of `f` at `x`.
pub fn finite_difference_jacobian<const N: usize, const M: usize>(
    f: impl Fn(&SMatrix<f64, N, 1>) -> SMatrix<f64, M, 1>,
    x: &SMatrix<f64, N, 1>,
) -> SMatrix<f64, M, N> {
    let mut jac = SMatrix::<f64, M, N>::zeros();
    for j in 0..N {
        let h = 1e-6 * x[j].abs().max(1.0);
        let mut plus = *x;
        let mut minus = *x;
        plus[j] += h;
        minus[j] -= h;
        jac.set_column(j, &((f(&plus) - f(&minus)) / (2.0 * h)));
    }
    jac
}

/// Relative tolerance of the automatic-differentiation checks.
pub const AD_TOLERANCE: f64 = 1e-12;
/// Relative tolerance of the central finite-difference checks (truncation
/// error O(h²) with h = 1e-6 plus rounding O(ε/h)).
pub const FD_TOLERANCE: f64 = 1e-6;

/// One row of a golden trace `golden/<run>.csv`: the library's trace row
/// (read with the csv crate by column name) and the golden-only mean thrust.
#[derive(Debug, Clone, Copy)]
pub struct GoldenRow {
    /// The trace file's columns.
    pub trace: TraceRow,
    /// Mean τ over the 0.1 s before this row, from τ at every RK4 step: the
    /// impulse per interval, insensitive to the phase of a chattering input.
    pub tau_mean: [f64; 3],
}

impl std::ops::Deref for GoldenRow {
    type Target = TraceRow;
    fn deref(&self) -> &TraceRow {
        &self.trace
    }
}

/// The golden-only columns.
#[derive(serde::Deserialize)]
struct TauMean {
    tau_mean_1: f64,
    tau_mean_2: f64,
    tau_mean_3: f64,
}

/// Golden rows from CSV text with the golden columns.
pub fn parse_golden(reader: impl std::io::Read, what: &str) -> Vec<GoldenRow> {
    let mut reader = csv::Reader::from_reader(reader);
    let headers = reader
        .headers()
        .unwrap_or_else(|e| panic!("{what}: {e}"))
        .clone();
    reader
        .records()
        .map(|record| {
            let record = record.unwrap_or_else(|e| panic!("{what}: {e}"));
            let trace: TraceRow = record
                .deserialize(Some(&headers))
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            let m: TauMean = record
                .deserialize(Some(&headers))
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            GoldenRow {
                trace,
                tau_mean: [m.tau_mean_1, m.tau_mean_2, m.tau_mean_3],
            }
        })
        .collect()
}

impl GoldenRow {
    /// η = (x, y, φ).
    pub fn eta(&self) -> Vector3<f64> {
        Vector3::new(self.x, self.y, self.phi)
    }
    /// η_d.
    pub fn eta_d(&self) -> Vector3<f64> {
        Vector3::new(self.x_d, self.y_d, self.phi_d)
    }
    /// s of (22).
    pub fn s(&self) -> Vector3<f64> {
        Vector3::new(self.s_1, self.s_2, self.s_3)
    }
    /// η_e = η − η_d (20).
    pub fn eta_e(&self) -> Vector3<f64> {
        self.eta() - self.eta_d()
    }
    /// σ_e = R(φ)ν − R(φ_d)ν_d (15), (20), written out here with cos and sin
    /// rather than through the library's rotation.
    pub fn sigma_e(&self) -> Vector3<f64> {
        let earth = |phi: f64, u: f64, v: f64, r: f64| {
            Vector3::new(
                phi.cos() * u - phi.sin() * v,
                phi.sin() * u + phi.cos() * v,
                r,
            )
        };
        earth(self.phi, self.u, self.v, self.r) - earth(self.phi_d, self.u_d, self.v_d, self.r_d)
    }
    /// The observed quantity minus its estimate, x − x̂ (observer runs only).
    pub fn estimation_error(&self) -> Option<Vector3<f64>> {
        Some(Vector3::new(
            self.true_1? - self.est_1?,
            self.true_2? - self.est_2?,
            self.true_3? - self.est_3?,
        ))
    }
}

/// The committed golden trace of `run`, parsed by column name.
pub fn golden_rows(run: &str) -> Vec<GoldenRow> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("golden")
        .join(format!("{run}.csv"));
    let file = std::fs::File::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (regenerate with UPDATE_GOLDEN=1)", path.display()));
    parse_golden(file, &path.display().to_string())
}

/// The Lemma 1 t_f certificate of the report's grid for the Section 5 gains
/// (k = 5, `rho` = 0.7 or 0.3), computed once per test binary.
pub fn section5_certificate(rho: f64) -> &'static asv_fixed_time::certificate::SettlingCertificate {
    use asv_fixed_time::control::{FixedTimeGains, FixedTimeLaw};
    use std::sync::OnceLock;
    static CERTIFICATES: [OnceLock<asv_fixed_time::certificate::SettlingCertificate>; 2] =
        [OnceLock::new(), OnceLock::new()];
    let slot = match rho {
        0.7 => 0,
        0.3 => 1,
        _ => panic!("no Section 5 run has rho = {rho}"),
    };
    CERTIFICATES[slot].get_or_init(|| {
        let law = FixedTimeLaw::new(FixedTimeGains::uniform(rho, 5.0)).unwrap();
        asv_fixed_time::certificate::standard_lemma1_certificate(&law).unwrap()
    })
}

/// The last recorded time at which `value` is at or above `level` (`None`
/// if never). A bound T on the time after which `value` stays below `level`
/// is refuted by the record exactly when this is ≥ T: no grid slack is needed.
pub fn last_time_at_or_above(times: &[f64], values: &[f64], level: f64) -> Option<f64> {
    times
        .iter()
        .zip(values)
        .filter(|(_, v)| v.is_nan() || v.abs() >= level)
        .map(|(t, _)| *t)
        .next_back()
}

/// The first recorded time after which ‖η_e‖∞ stays below `level` (`None`:
/// still at or above it at the last record; `Some(0.0)`: below throughout).
pub fn eta_settling(trace: &asv_fixed_time::sim::Trace, level: f64) -> Option<f64> {
    match trace.samples.iter().rposition(|p| p.eta_e.amax() >= level) {
        Some(k) if k + 1 == trace.samples.len() => None,
        Some(k) => Some(trace.samples[k + 1].t),
        None => Some(0.0),
    }
}

/// max ‖η_e‖∞ over the records from time `from` on.
pub fn late_eta_error(trace: &asv_fixed_time::sim::Trace, from: f64) -> f64 {
    trace
        .samples
        .iter()
        .filter(|p| p.t >= from)
        .map(|p| p.eta_e.amax())
        .fold(0.0, f64::max)
}

/// A fixed-time law (3) with ϱ = `rho` and every other gain 5.
pub fn fixed_time(rho: f64) -> FixedTimeLaw {
    FixedTimeLaw::new(FixedTimeGains::uniform(rho, 5.0)).unwrap()
}

/// A reaching law (27) with ξ₁ = 3, ξ₂ = 4 (unequal, so a swap shows), β = 2.
pub fn reaching(alpha: f64) -> ReachingLaw {
    ReachingLaw::new(ReachingGains {
        xi_1: 3.0,
        xi_2: 4.0,
        alpha,
        beta: 2.0,
    })
    .unwrap()
}

/// A preset scenario by name.
pub fn preset(name: &str) -> Scenario {
    Scenario::preset(name).unwrap()
}

/// The scenario with a shorter horizon (same step and recording).
pub fn with_horizon(sc: Scenario, horizon: f64) -> Scenario {
    Scenario {
        sim: SimConfig { horizon, ..sc.sim },
        ..sc
    }
}

/// A fresh directory `asv-fixed-time-test-{tag}-…` under the system's
/// temporary directory, removed when the guard drops, also when the test
/// fails (a panic unwinds through the guard).
pub fn fresh_dir(tag: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("asv-fixed-time-test-{tag}-"))
        .tempdir()
        .unwrap()
}

/// The reference model (13)–(14) of a built scenario from its initial
/// desired state at t = 0, RK4 at ≤ 1 ms: what the tests' own sampled loops
/// advance (the library's loop builds its own).
pub fn scenario_reference(
    sc: &Scenario,
    built: &asv_fixed_time::scenario::ScenarioParts,
) -> asv_fixed_time::reference::ReferenceModel<asv_fixed_time::reference::PeriodicThrust> {
    asv_fixed_time::reference::ReferenceModel::new(asv_fixed_time::reference::ReferenceModelSpec {
        model: built.model,
        thrust: built.thrust,
        t0: 0.0,
        eta_d: sc.initial.eta_d.into(),
        nu_d: sc.initial.nu_d.into(),
        max_step: 1e-3,
    })
    .unwrap()
}

/// The built scenario's plant (6)–(7) under its disturbance over `n` RK4
/// steps of `h` from t with τ held: the tests' own loops' plant.
pub fn plant_over(
    built: &asv_fixed_time::scenario::ScenarioParts,
    tau: &nalgebra::Vector3<f64>,
    t: f64,
    x: nalgebra::SVector<f64, 6>,
    h: f64,
    n: usize,
) -> nalgebra::SVector<f64, 6> {
    use nalgebra::SVector;
    let f = |s: f64, x: &SVector<f64, 6>| {
        let (a, b) = built.plant.plant_rhs(
            &x.fixed_rows::<3>(0).into_owned(),
            &x.fixed_rows::<3>(3).into_owned(),
            tau,
            &built.disturbance.value(s),
        );
        SVector::<f64, 6>::from_iterator(a.iter().chain(&b).copied())
    };
    (0..n).fold(x, |x, j| {
        asv_fixed_time::ode::rk4_step(f, t + j as f64 * h, &x, h)
    })
}
