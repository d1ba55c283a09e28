//! The paper's time bounds as formulas: the reaching time T₀ of Lemma 2
//! applied to (27), the exact reaching time of (25) and its supremum, and the
//! observer time bound after (30), and the margins of the uniform
//! observer's convergence condition. The Lemma 1 settling time t_f, for which
//! the paper gives no formula, is a numerical certificate, beside this file
//! (`certificate`); Assumptions 1 and 2 are measured along runs by the report.

use nalgebra::Vector3;

use crate::control::{ObserverGains, ReachingGains, UniformCondition, UniformObserverGains};
use crate::error::ParameterError;
use crate::scalar::math;

/// T₀ of Theorem 1, Lemma 2 applied per component to V = sᵢ²/2 (errata E6):
/// V̇ = −2^((α+1)/2)ξ₁V^((α+1)/2) − 2^((β+1)/2)ξ₂V^((β+1)/2), so
/// T₀ = 1/(2^((α−1)/2) ξ₁(1−α)) + 1/(2^((β−1)/2) ξ₂(β−1)).
/// The same formula is T₁ of Theorem 2 and T₂ of Theorem 3.
pub fn reaching_time_bound(g: &ReachingGains) -> f64 {
    1.0 / (math::powf(2f64, (g.alpha - 1.0) / 2.0) * g.xi_1 * (1.0 - g.alpha))
        + 1.0 / (math::powf(2f64, (g.beta - 1.0) / 2.0) * g.xi_2 * (g.beta - 1.0))
}

/// Where, in u = ln s, the log-grid quadrature of the reaching-time integral
/// starts and, for the supremum, ends: below `low` the ξ₂ term is below
/// 1e-12 of the ξ₁ term, above `high` the ξ₁ term is below 1e-3 of the ξ₂
/// term (the series of [`power_series_integral`] converges fast beyond
/// both). In ln s, so that no clamp is needed where β − α is small and the
/// gains far apart (s would leave f64's range, and a clamped point would
/// leave the series too slow to converge).
fn quadrature_limits(g: &ReachingGains) -> (f64, f64) {
    let gap = g.beta - g.alpha;
    let ratio = math::ln(g.xi_1 / g.xi_2);
    let low = ((math::ln(1e-12f64) + ratio) / gap).min(math::ln(1e-12f64));
    let high = ((math::ln(1e3f64) + ratio) / gap).max(math::ln(1e12f64));
    (low, high)
}

/// ∫ ds/(c s^p (1 + r s^δ)) over [0, a] (`from_zero`, needs r a^δ < 1, δ > 0)
/// or over [a, ∞) (needs r a^δ < 1, δ < 0), a = e^`ln_a`, by the geometric
/// series Σ_k (−r)^k ∫ s^(kδ − p) ds, eight terms.
fn power_series_integral(c: f64, p: f64, r: f64, delta: f64, ln_a: f64, from_zero: bool) -> f64 {
    (0..8)
        .map(|k| {
            let e = 1.0 - p + k as f64 * delta;
            let term = math::powi(-r, k) * math::exp(e * ln_a) / (c * e);
            if from_zero {
                term
            } else {
                -term
            }
        })
        .sum()
}

/// Composite 4-point Gauss–Legendre quadrature of ∫ h(u) du over [a, b],
/// `panels` panels (the reaching-time integrand in u = ln s, ds = s du).
fn log_grid_quadrature(h: impl Fn(f64) -> f64, a: f64, b: f64, panels: usize) -> f64 {
    const NODES: [(f64, f64); 4] = [
        (-0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
        (-0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.339_981_043_584_856_3, 0.652_145_154_862_546_1),
        (0.861_136_311_594_052_6, 0.347_854_845_137_453_9),
    ];
    let mut total = 0.0;
    for k in 0..panels {
        let u0 = a + (b - a) * k as f64 / panels as f64;
        let u1 = a + (b - a) * (k + 1) as f64 / panels as f64;
        let (mid, half) = (0.5 * (u0 + u1), 0.5 * (u1 - u0));
        for (x, w) in NODES {
            total += w * half * h(mid + half * x);
        }
    }
    total
}

/// The reaching time of (25) from s₀ = e^`ln_s0`, ∫₀^s₀ ds/(ξ₁s^α + ξ₂s^β)
/// (Lemma 2's integral): the power series up to the quadrature's low point,
/// the log grid in u = ln s beyond it.
fn reaching_time_to(g: &ReachingGains, ln_s0: f64) -> f64 {
    // s/(ξ₁s^α + ξ₂s^β) at s = e^u, written so that no power of s is formed.
    let h = |u: f64| {
        1.0 / (g.xi_1 * math::exp((g.alpha - 1.0) * u) + g.xi_2 * math::exp((g.beta - 1.0) * u))
    };
    let (low, _) = quadrature_limits(g);
    let a = ln_s0.min(low);
    let head = power_series_integral(g.xi_1, g.alpha, g.xi_2 / g.xi_1, g.beta - g.alpha, a, true);
    if ln_s0 <= a {
        return head;
    }
    let panels = (((ln_s0 - a) / 0.02).ceil() as usize).clamp(400, 40_000);
    head + log_grid_quadrature(h, a, ln_s0, panels)
}

/// The exact reaching time of ṡ = −ξ₁⌈s⌋^α − ξ₂⌈s⌋^β (25) from s₀:
/// T(s₀) = ∫₀^|s₀| ds / (ξ₁s^α + ξ₂s^β), by composite Gauss–Legendre
/// quadrature on a logarithmic grid, with the piece near 0 (where the
/// integrand is ~ s^−α) summed as a convergent power series.
/// Lemma 2 bounds it by T₀ for every s₀ ([`reaching_time_bound`]); its
/// supremum over s₀ is [`reaching_time_supremum`].
pub fn exact_reaching_time(g: &ReachingGains, s0: f64) -> f64 {
    let s0 = s0.abs();
    if s0 == 0.0 {
        return 0.0;
    }
    reaching_time_to(g, math::ln(s0))
}

/// The least upper bound of the reaching time of ṡ = −ξ₁⌈s⌋^α − ξ₂⌈s⌋^β
/// (25) over every s(0), in closed form:
///
/// T* = ∫₀^∞ ds/(ξ₁s^α + ξ₂s^β) = Γ(m)Γ(1 − m) ξ₁^(m−1) ξ₂^(−m) / (β − α),
/// m = (1 − α)/(β − α) ∈ (0, 1),
///
/// evaluated with the reflection formula Γ(m)Γ(1 − m) = π/sin(πm).
/// T* ≤ [`reaching_time_bound`] (T₀ of Lemma 2), and no smaller bound holds
/// for every s(0).
///
/// ## Reference
///
/// R. Aldana-López, D. Gómez-Gutiérrez, E. Jiménez-Rodríguez,
/// J. D. Sánchez-Torres and M. Defoort, "Enhancing the settling time
/// estimation of a class of fixed-time stable systems", Int. J. Robust
/// Nonlinear Control 29(12), 2019 (arXiv:1809.07012): the case k = 1 of their
/// Γ(m_p)Γ(m_q)/(α^k Γ(k)(q − p))·(α/β)^(m_p). Checked against the integral in
/// `verification/` and against the quadrature of [`reaching_time_supremum`].
pub fn reaching_time_least_upper_bound(g: &ReachingGains) -> f64 {
    let m = (1.0 - g.alpha) / (g.beta - g.alpha);
    let reflection = core::f64::consts::PI / math::sin(core::f64::consts::PI * m);
    reflection * math::powf(g.xi_1, m - 1.0) * math::powf(g.xi_2, -m) / (g.beta - g.alpha)
}

/// sup over s₀ of the exact reaching time: ∫₀^∞ ds/(ξ₁s^α + ξ₂s^β), which is
/// finite for α < 1 < β (the fixed-time property of (25)), by quadrature: the
/// log-grid quadrature of [`exact_reaching_time`] up to a point past which
/// the ξ₁ term is below 1e-3 of the ξ₂ term, plus the tail beyond it as a
/// convergent power series. An independent evaluation of what
/// [`reaching_time_least_upper_bound`] gives in closed form.
pub fn reaching_time_supremum(g: &ReachingGains) -> f64 {
    let (_, high) = quadrature_limits(g);
    reaching_time_to(g, high)
        + power_series_integral(
            g.xi_2,
            g.beta,
            g.xi_1 / g.xi_2,
            g.alpha - g.beta,
            high,
            false,
        )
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
    /// The observer law has no bound in this crate; the text says why.
    NotAvailable(&'static str),
}

impl core::fmt::Display for ObserverBoundUndefined {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::GammaNotAboveOne(g) => write!(f, "gamma = {g} <= 1 (the bound needs gamma > 1)"),
            Self::GainNotAboveRateBound { beta, kappa } => {
                write!(f, "beta = {beta} <= kappa = {kappa}")
            }
            Self::NonPositiveFactor(v) => write!(f, "1/M - h(lambda_1)/lambda_1 = {v} <= 0"),
            Self::NotAvailable(why) => f.write_str(why),
        }
    }
}

/// The observer time bound after (30) (and (38) with κ = h₀), for one axis,
/// with the reading of errata E9 (M = β − κ, m = β + κ, β the switching gain):
/// t ≤ (1/(λ₂(γ−1)ε^(γ−1)) + 2ε^(1/2)/λ₁)(1 + 1/(m(1/M − h(λ₁)/λ₁))),
/// h(λ₁) = 1/λ₁ + (2e/(mλ₁))^(1/3), minimised over ε > 0 (the paper leaves
/// ε free). Source: the formula as printed after (30), from refs. \[36\], \[37\].
/// The printed "1/m(1/M − h(λ₁)/λ₁)" is read as 1/(m·(1/M − h(λ₁)/λ₁)); the
/// typesetting leaves this open (errata E9).
///
/// # Errors
///
/// [`ObserverBoundUndefined::GammaNotAboveOne`] if γ ≤ 1,
/// [`ObserverBoundUndefined::GainNotAboveRateBound`] if β ≤ κ, and
/// [`ObserverBoundUndefined::NonPositiveFactor`] if 1/M − h(λ₁)/λ₁ ≤ 0.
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
    let h = 1.0 / lambda_1 + math::cbrt(2.0 * core::f64::consts::E / (small_m * lambda_1));
    let inner = 1.0 / big_m - h / lambda_1;
    if inner <= 0.0 {
        return Err(ObserverBoundUndefined::NonPositiveFactor(inner));
    }
    let factor = 1.0 + 1.0 / (small_m * inner);
    // g(ε) = a ε^(1−γ) + b ε^(1/2) has its minimum where g'(ε) = 0:
    // ε* = (2a(γ−1)/b)^(1/(γ−1/2)) with a = 1/(λ₂(γ−1)), b = 2/λ₁.
    let a = 1.0 / (lambda_2 * (gamma - 1.0));
    let b = 2.0 / lambda_1;
    let eps = math::powf(2.0 * a * (gamma - 1.0) / b, 1.0 / (gamma - 0.5));
    Ok((a * math::powf(eps, 1.0 - gamma) + b * math::sqrt(eps)) * factor)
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

/// The relative margins of the uniform observer's condition on one axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ConditionMargin {
    /// k₂μ₁²/(2L) − 1 = k₂/δ − 1: how far the sign gain exceeds the rate
    /// bound L (k₂ > δ).
    pub switching: f64,
    /// k₁/(√(k₂ + δ) − √(k₂ − δ)) − 1: how far k₁ exceeds its lower limit.
    pub correction: f64,
}

/// The relative margins of the uniform observer's condition
/// ([`UniformObserverGains::condition`]) on `axis` at rate bound
/// `rate_bound` (`None` where the condition fails).
///
/// # Errors
///
/// As [`UniformObserverGains::condition`]: an axis ≥ 3, a negative or
/// non-finite bound, or invalid gains.
pub fn condition_margin(
    gains: &UniformObserverGains,
    axis: usize,
    rate_bound: f64,
) -> Result<Option<ConditionMargin>, ParameterError> {
    let UniformCondition::Holds { k_1_min } = gains.condition(axis, rate_bound)? else {
        return Ok(None);
    };
    let delta = 2.0 * rate_bound / (gains.mu_1[axis] * gains.mu_1[axis]);
    Ok(Some(ConditionMargin {
        switching: gains.k_2[axis] / delta - 1.0,
        correction: gains.k_1[axis] / k_1_min - 1.0,
    }))
}
