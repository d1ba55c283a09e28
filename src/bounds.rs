//! The paper's time bounds as computable certificates: the reaching time T₀
//! of Lemma 2 applied to (27), the Lemma 1 settling time t_f (numerical
//! certificate; the paper gives no formula), the observer time bound after
//! (30). The measured checks of Assumptions 1 and 2 are in
//! [`crate::report::metrics::AssumptionCheck`].

use nalgebra::Vector3;

use crate::control::{FixedTimeLaw, ObserverGains, ReachingGains};

/// T₀ of Theorem 1, Lemma 2 applied per component to V = sᵢ²/2 (errata E6):
/// V̇ = −2^((α+1)/2)ξ₁V^((α+1)/2) − 2^((β+1)/2)ξ₂V^((β+1)/2), so
/// T₀ = 1/(2^((α−1)/2) ξ₁(1−α)) + 1/(2^((β−1)/2) ξ₂(β−1)).
/// The same formula is T₁ of Theorem 2 and T₂ of Theorem 3.
pub fn reaching_time_bound(g: &ReachingGains) -> f64 {
    1.0 / (2f64.powf((g.alpha - 1.0) / 2.0) * g.xi_1 * (1.0 - g.alpha))
        + 1.0 / (2f64.powf((g.beta - 1.0) / 2.0) * g.xi_2 * (g.beta - 1.0))
}

/// The exact reaching time of ṡ = −ξ₁⌈s⌋^α − ξ₂⌈s⌋^β (25) from s₀:
/// T(s₀) = ∫₀^|s₀| ds / (ξ₁s^α + ξ₂s^β), by composite Gauss–Legendre
/// quadrature on a logarithmic grid (the integrand is ~ s^−α at 0).
/// Lemma 2 bounds it by T₀ for every s₀ ([`reaching_time_bound`]); its
/// supremum over s₀ is [`reaching_time_supremum`].
pub fn exact_reaching_time(g: &ReachingGains, s0: f64) -> f64 {
    let s0 = s0.abs();
    if s0 == 0.0 {
        return 0.0;
    }
    let f = |s: f64| 1.0 / (g.xi_1 * s.powf(g.alpha) + g.xi_2 * s.powf(g.beta));
    // ∫₀^a s^−α ds part near 0 is done analytically on [0, a] with the ξ₂ term
    // dropped (relative error ≤ (ξ₂/ξ₁) a^(β−α)), a = 1e-12·max(1, s0).
    let a = (1e-12 * s0.max(1.0)).min(s0);
    let head = a.powf(1.0 - g.alpha) / (g.xi_1 * (1.0 - g.alpha));
    const NODES: [(f64, f64); 4] = [
        (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    ];
    let panels = 4000;
    let (la, lb) = (a.ln(), s0.ln());
    let mut total = head;
    for k in 0..panels {
        let u0 = la + (lb - la) * k as f64 / panels as f64;
        let u1 = la + (lb - la) * (k + 1) as f64 / panels as f64;
        let (mid, half) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
        for (x, w) in NODES {
            let s = (mid + half * x).exp();
            total += w * half * f(s) * s; // ds = s du
        }
    }
    total
}

/// sup over s₀ of the exact reaching time: ∫₀^∞ ds/(ξ₁s^α + ξ₂s^β), which is
/// finite for α < 1 < β (the fixed-time property of (25)), evaluated as
/// [`exact_reaching_time`] at s₀ = 1e12 plus the analytic tail.
pub fn reaching_time_supremum(g: &ReachingGains) -> f64 {
    let big = 1e12_f64;
    exact_reaching_time(g, big) + big.powf(1.0 - g.beta) / (g.xi_2 * (g.beta - 1.0))
}

/// A numerical certificate for the Lemma 1 settling time t_f.
#[derive(Debug, Clone, PartialEq)]
pub struct SettlingCertificate {
    /// The largest measured settling time over the grid.
    pub grid_supremum: f64,
    /// The initial state (x₁, x₂) where it was measured.
    pub argmax: (f64, f64),
    /// The bound t_f: the grid supremum plus the geometric tail beyond the
    /// grid's largest radius (see [`lemma1_settling_certificate`]).
    pub bound: f64,
    /// Settling times along the radius, one per decade, for the direction of
    /// the argmax (how the time grows with the initial state).
    pub decade_times: Vec<(f64, f64)>,
    /// The ratio q of successive per-decade increments in the far field.
    pub tail_ratio: f64,
    /// Settling threshold on |x|∞.
    pub tolerance: f64,
    /// The gains of the law certified.
    pub gains: crate::control::FixedTimeGains,
}

/// Numerical certificate for t_f of Lemma 1 (the paper gives no bound, errata
/// E15). For initial states on a grid of `directions` angles × the
/// decades 10^`min_decade` … 10^`max_decade` in radius, the settling time to
/// |x|∞ < `tolerance` is measured with the adaptive pair.
///
/// Why the grid supremum bounds all states: the closed loop is bi-limit
/// homogeneous (errata R6; Andrieu, Praly and Astolfi, SIAM J. Control Optim.
/// 47(4), 2008, and ref. [33]): its ϱ' part has degree κ∞ = (1−ϱ)/(2−ϱ) > 0,
/// so far from the origin the time to cross a decade of radius shrinks by
/// ≈ q = 10^(−κ∞) per decade. The certificate measures q on the outermost
/// decades and adds the geometric tail Δ·q/(1−q) of the last increment Δ; it is
/// a numerical certificate, not a proof, and says so.
pub fn lemma1_settling_certificate(
    law: &FixedTimeLaw,
    directions: usize,
    min_decade: i32,
    max_decade: i32,
    tolerance: f64,
    horizon: f64,
) -> SettlingCertificate {
    // Each run stops once |x|∞ < tolerance·1e-3: near the origin the ϱ₁, ϱ₂
    // part is homogeneous of negative degree, so a trajectory from a ball of
    // radius r stays within c·r with c independent of r and does not return above
    // the tolerance; without the stop the error control grinds on at x ≈ 0.
    let settle = |x1: f64, x2: f64| -> f64 {
        crate::fixed_time::lemma1_settling_time(
            law,
            nalgebra::Vector2::new(x1, x2),
            tolerance,
            horizon,
        )
        .unwrap_or(f64::INFINITY)
    };
    let mut best = (f64::NEG_INFINITY, (0.0, 0.0), 0usize);
    for k in 0..directions {
        let angle = core::f64::consts::PI * k as f64 / directions as f64;
        let (s, c) = angle.sin_cos();
        for decade in min_decade..=max_decade {
            let r = 10f64.powi(decade);
            // Both half-planes: the law is odd, so (−x) settles like x.
            let t = settle(r * c, r * s);
            if t > best.0 {
                best = (t, (r * c, r * s), k);
            }
        }
    }
    let angle = core::f64::consts::PI * best.2 as f64 / directions as f64;
    let (s, c) = angle.sin_cos();
    let decade_times: Vec<(f64, f64)> = (min_decade..=max_decade)
        .map(|d| {
            let r = 10f64.powi(d);
            (r, settle(r * c, r * s))
        })
        .collect();
    let n = decade_times.len();
    let (tail_ratio, last_increment) = if n >= 3 {
        let d1 = decade_times[n - 2].1 - decade_times[n - 3].1;
        let d2 = decade_times[n - 1].1 - decade_times[n - 2].1;
        ((d2 / d1).clamp(0.0, 1.0), d2.max(0.0))
    } else {
        (1.0, f64::INFINITY)
    };
    let tail = if tail_ratio < 1.0 {
        last_increment * tail_ratio / (1.0 - tail_ratio)
    } else {
        f64::INFINITY
    };
    SettlingCertificate {
        grid_supremum: best.0,
        argmax: best.1,
        bound: best.0 + tail,
        decade_times,
        tail_ratio,
        tolerance,
        gains: *law.gains(),
    }
}

/// Why the observer time bound after (30) is not defined.
#[derive(Debug, Clone, PartialEq)]
pub enum ObserverBoundUndefined {
    /// γᵢ ≤ 1: the term 1/(λ₂(γ−1)ε^(γ−1)) is not a positive time (errata E8).
    GammaNotAboveOne(f64),
    /// βᵢ ≤ κᵢ: M = β − κ ≤ 0 (Assumption 1 or 2 fails).
    GainNotAboveRateBound {
        /// βᵢ.
        beta: f64,
        /// κᵢ (or h₀).
        kappa: f64,
    },
    /// 1/M − h(λ₁)/λ₁ ≤ 0: the last factor is not positive for any ε.
    NonPositiveFactor(f64),
}

impl core::fmt::Display for ObserverBoundUndefined {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::GammaNotAboveOne(g) => write!(f, "gamma = {g} <= 1 (the bound needs gamma > 1)"),
            Self::GainNotAboveRateBound { beta, kappa } => {
                write!(f, "beta = {beta} <= kappa = {kappa}")
            }
            Self::NonPositiveFactor(v) => write!(f, "1/M - h(lambda_1)/lambda_1 = {v} <= 0"),
        }
    }
}

/// The observer time bound after (30) (and (38) with κ = h₀), for one axis,
/// with the reading of errata E9 (M = β − κ, m = β + κ, β the switching gain):
/// t ≤ (1/(λ₂(γ−1)ε^(γ−1)) + 2ε^(1/2)/λ₁)(1 + 1/(m(1/M − h(λ₁)/λ₁))),
/// h(λ₁) = 1/λ₁ + (2e/(mλ₁))^(1/3), minimised over ε > 0 (the paper leaves
/// ε free). Source: the formula as printed after (30), from refs. [36], [37].
/// The printed "1/m(1/M − h(λ₁)/λ₁)" is read as 1/(m·(1/M − h(λ₁)/λ₁)); the
/// typesetting leaves this open (errata E9).
pub fn observer_time_bound(
    lambda_1: f64,
    lambda_2: f64,
    gamma: f64,
    beta: f64,
    kappa: f64,
) -> Result<f64, ObserverBoundUndefined> {
    if gamma <= 1.0 {
        return Err(ObserverBoundUndefined::GammaNotAboveOne(gamma));
    }
    if beta <= kappa {
        return Err(ObserverBoundUndefined::GainNotAboveRateBound { beta, kappa });
    }
    let big_m = beta - kappa;
    let small_m = beta + kappa;
    let h = 1.0 / lambda_1 + (2.0 * core::f64::consts::E / (small_m * lambda_1)).cbrt();
    let inner = 1.0 / big_m - h / lambda_1;
    if inner <= 0.0 {
        return Err(ObserverBoundUndefined::NonPositiveFactor(inner));
    }
    let factor = 1.0 + 1.0 / (small_m * inner);
    // g(ε) = a ε^(1−γ) + b ε^(1/2) has its minimum where g'(ε) = 0:
    // ε* = (2a(γ−1)/b)^(1/(γ−1/2)) with a = 1/(λ₂(γ−1)), b = 2/λ₁.
    let a = 1.0 / (lambda_2 * (gamma - 1.0));
    let b = 2.0 / lambda_1;
    let eps = (2.0 * a * (gamma - 1.0) / b).powf(1.0 / (gamma - 0.5));
    Ok((a * eps.powf(1.0 - gamma) + b * eps.sqrt()) * factor)
}

/// Per-axis observer bounds for `gains` against rate bounds κ (Assumption 1)
/// or h₀ (Assumption 2).
pub fn observer_time_bounds(
    gains: &ObserverGains,
    kappa: &Vector3<f64>,
) -> [Result<f64, ObserverBoundUndefined>; 3] {
    core::array::from_fn(|i| {
        observer_time_bound(
            gains.lambda_1[i],
            gains.lambda_2[i],
            gains.gamma[i],
            gains.beta[i],
            kappa[i],
        )
    })
}
