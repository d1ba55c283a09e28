//! Beyond the paper: the uniform observer beside the paper's (29)/(37).
//!
//! Sections 5.2 and 5.3 rerun with [`ObserverLaw::Uniform`] in the slots of
//! (29)/(37) (runs `ftdo-ismc-uniform`, `ftuo-ismc-uniform`), the
//! observer's convergence condition checked on each axis against the rate
//! bound of its perturbation, and the two observers' error dynamics swept
//! over decades of initial estimation error with the same verdict as the
//! paper's claims ([`crate::decades::assess`]).

use std::collections::BTreeMap;

use crate::plot::Rgb;
use crate::scalar::math;

use super::schema::{
    BeyondThePaper, ClaimEvidence, ObserverPair, RunOutcome, SupremumEvidence, SweepClaim,
};
use crate::analysis::bounds::condition_margin;
use crate::analysis::verdict::Verdict;
use crate::control::{EstimateKind, ObserverLaw, UniformCondition};
use crate::decades::{
    observer_growth, observer_settling_time, observer_supremum, Growth, ObserverErrorSweep,
    SupremumGrid,
};
use crate::plot::{
    add_unsettled_rows, Figure, Mark, Panel, Series, Stroke, BLUE, GREEN, ORANGE, UNSETTLED_NOTE,
};
use crate::scenario::DisturbanceSpec;
use crate::scenario::Preset;
use crate::sim::SimulationError;

/// The paper's runs with an observer and their uniform-observer reruns.
pub(crate) const OBSERVER_PAIRS: [(&str, &str, &str); 2] = [
    (
        "5.2",
        Preset::FtdoIsmc.name(),
        Preset::FtdoIsmcUniform.name(),
    ),
    (
        "5.3",
        Preset::FtuoIsmc.name(),
        Preset::FtuoIsmcUniform.name(),
    ),
];

/// Decades of initial estimation error swept for both observers, 1e0 … 1e4.
pub(crate) const SWEEP_DECADES: (i32, i32) = (0, 4);

/// The longer sweep of the uniform observer alone, 1e0 … 1e8 (the paper's
/// observer would need about 1e8/β s of simulated time there).
pub(crate) const EXTENDED_DECADES: (i32, i32) = (0, 8);

/// |χ₁| below this counts as converged (as in the report's observer sweeps).
pub(crate) const SWEEP_THRESHOLD: f64 = 0.2;

/// The RK4 step of the supremum's grid runs (s): 10× the decade sweeps'
/// 1e-4, which keeps the 192 runs per axis of [`SupremumGrid::report`] to
/// about 0.35 s of `reproduce` each (2 cores); the largest run is rerun at
/// h/2, h/4 and 1e-4 beside it.
pub(crate) const SUPREMUM_STEP: f64 = 1e-3;

/// The supremum of `sweep`'s settling time over [`SupremumGrid::report`] at
/// [`SUPREMUM_STEP`], and its largest run again at h/2, h/4 and `sweep.step`
/// (none if no run settled).
pub(crate) fn supremum_evidence(
    sweep: &ObserverErrorSweep,
) -> Result<SupremumEvidence, SimulationError> {
    let grid = SupremumGrid::report();
    let coarse = ObserverErrorSweep {
        step: SUPREMUM_STEP,
        ..*sweep
    };
    let supremum = observer_supremum(&coarse, &grid)?;
    let mut at_finer_steps = Vec::new();
    if let Some(worst) = supremum.worst {
        for step in [SUPREMUM_STEP / 2.0, SUPREMUM_STEP / 4.0, sweep.step] {
            let rerun = ObserverErrorSweep {
                step,
                phase: worst.phase,
                ..*sweep
            };
            at_finer_steps.push((step, observer_settling_time(&rerun, worst.start)?.ok()));
        }
    }
    Ok(SupremumEvidence {
        grid,
        step: SUPREMUM_STEP,
        supremum,
        at_finer_steps,
    })
}

/// A run or measurement the uniform-observer study takes from the report's
/// runs and did not find there.
fn missing(what: &'static str) -> SimulationError {
    SimulationError::Invariant(what)
}

/// The comparison on the pairs of [`OBSERVER_PAIRS`] present in `outcomes`
/// (`None` if none is); `progress` is told of each sweep.
pub(crate) fn uniform_observer_study(
    outcomes: &BTreeMap<String, RunOutcome>,
    progress: &mut dyn FnMut(&str),
) -> Result<Option<BeyondThePaper>, SimulationError> {
    let mut pairs = Vec::new();
    let mut sweeps = Vec::new();
    let mut extended_sweeps = Vec::new();
    let (mut paper_verdicts, mut uniform_verdicts, mut extended_verdicts) =
        (Vec::new(), Vec::new(), Vec::new());
    for (section, paper_name, uniform_name) in OBSERVER_PAIRS {
        let (Some(paper), Some(uniform)) = (outcomes.get(paper_name), outcomes.get(uniform_name))
        else {
            continue;
        };
        let paper_gains = paper.scenario.law.paper_observer().ok_or_else(|| {
            missing(
                "the uniform-observer comparison needs the paper's run to have an [observer] table",
            )
        })?;
        let uniform_gains = uniform
            .scenario
            .law
            .uniform_observer()
            .ok_or_else(|| missing("the uniform-observer comparison needs the rerun to have a [uniform_observer] table"))?;
        let Some(paper_assumption) = paper.summary.metrics.assumption.as_ref() else {
            return Err(missing(
                "the uniform-observer comparison needs observer measurements on the paper's run",
            ));
        };
        let (amplitude_rate, omega) = match paper.scenario.disturbance {
            DisturbanceSpec::Sinusoidal {
                amplitude,
                angular_frequency,
                ..
            } => (
                core::array::from_fn::<f64, 3, _>(|i| (amplitude[i] * angular_frequency[i]).abs()),
                angular_frequency,
            ),
            DisturbanceSpec::None => ([0.0; 3], [0.0; 3]),
        };
        let lumped = paper.trace.estimate_kind == Some(EstimateKind::LumpedDisturbance);
        let kappa: [f64; 3] = if lumped {
            paper_assumption.sup_rate
        } else {
            amplitude_rate
        };
        let mut condition = [UniformCondition::Holds { k_1_min: 0.0 }; 3];
        for (i, c) in condition.iter_mut().enumerate() {
            *c = uniform_gains
                .condition(i, kappa[i])
                .map_err(SimulationError::Parameter)?;
        }
        let paper_assumption_holds: [bool; 3] =
            core::array::from_fn(|i| paper_gains.beta[i] > kappa[i]);
        let mut margin = [None; 3];
        let mut supremum = [None, None, None];
        for axis in 0..3 {
            progress(&format!(
                "uniform observer vs paper's, {section} axis {}",
                axis + 1
            ));
            let sweep = |observer, decades| ObserverErrorSweep {
                observer,
                axis,
                kappa: kappa[axis],
                omega: omega[axis],
                phase: 0.0,
                decades,
                threshold: SWEEP_THRESHOLD,
                step: 1e-4,
                bound: None,
            };
            let label = |claim_id: SweepClaim, mut sweep: Growth| {
                sweep.claim = format!(
                    "{section} ({paper_name}) axis {}: {}",
                    axis + 1,
                    sweep.claim
                );
                ClaimEvidence { claim_id, sweep }
            };
            let p = label(
                SweepClaim::BeyondPaperObserver,
                observer_growth(&sweep(ObserverLaw::Paper(paper_gains), SWEEP_DECADES))?,
            );
            let u = label(
                SweepClaim::BeyondUniformObserver,
                observer_growth(&sweep(ObserverLaw::Uniform(uniform_gains), SWEEP_DECADES))?,
            );
            let x = label(
                SweepClaim::BeyondUniformObserver,
                observer_growth(&sweep(
                    ObserverLaw::Uniform(uniform_gains),
                    EXTENDED_DECADES,
                ))?,
            );
            if paper_assumption_holds[axis] {
                paper_verdicts.push(p.sweep.verdict);
            }
            if condition[axis].holds() {
                uniform_verdicts.push(u.sweep.verdict);
                extended_verdicts.push(x.sweep.verdict);
                progress(&format!(
                    "uniform observer's supremum over phases and starts, {section} axis {}",
                    axis + 1
                ));
                margin[axis] = condition_margin(&uniform_gains, axis, kappa[axis])
                    .map_err(SimulationError::Parameter)?;
                supremum[axis] = Some(supremum_evidence(&sweep(
                    ObserverLaw::Uniform(uniform_gains),
                    EXTENDED_DECADES,
                ))?);
            }
            sweeps.push(p);
            sweeps.push(u);
            extended_sweeps.push(x);
        }
        pairs.push(ObserverPair {
            section: section.into(),
            paper_run: paper_name.into(),
            uniform_run: uniform_name.into(),
            rate_bound: kappa,
            paper_assumption: paper_assumption_holds,
            condition,
            margin,
            supremum,
        });
    }
    if pairs.is_empty() {
        return Ok(None);
    }
    let combine = |v: Vec<Verdict>| Verdict::all(v);
    Ok(Some(BeyondThePaper {
        pairs,
        sweeps,
        extended_sweeps,
        paper_verdict: combine(paper_verdicts),
        uniform_verdict: combine(uniform_verdicts),
        uniform_extended_verdict: combine(extended_verdicts),
    }))
}

/// Figure 18 (beyond the paper): log₁₀ of the observer convergence time
/// against log₁₀ of the initial estimation error, one panel per section;
/// the paper's observer solid, the uniform observer dashed (its 1e0 … 1e8
/// sweep), one colour per axis, a dot at every decade swept. A decade that
/// did not settle is a cross in its line's colour above the data.
pub(crate) fn convergence_figure(b: &BeyondThePaper) -> Figure {
    const AXIS_COLORS: [Rgb; 3] = [BLUE, ORANGE, GREEN];
    let points = |g: &Growth| -> Vec<(f64, f64)> {
        g.scales
            .iter()
            .zip(&g.times)
            .filter_map(|(r, t)| {
                t.filter(|t| *t > 0.0)
                    .map(|t| (math::log10(*r), math::log10(t)))
            })
            .collect()
    };
    let unsettled = |g: &Growth| -> Vec<f64> {
        g.scales
            .iter()
            .zip(&g.times)
            .filter(|(_, t)| !t.is_some_and(|t| t > 0.0))
            .map(|(r, _)| math::log10(*r))
            .collect()
    };
    let panels = b
        .pairs
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let mut series = Vec::new();
            let mut never = Vec::new();
            for (axis, color) in AXIS_COLORS.into_iter().enumerate() {
                // The study's layout: per pair and axis, sweeps holds the
                // paper's observer then the uniform one, extended_sweeps the
                // uniform one alone; a shorter (hand-built) value draws less.
                let swept = [
                    (
                        b.sweeps.get(6 * k + 2 * axis).map(|e| &e.sweep),
                        "paper's observer",
                        Stroke::Solid,
                    ),
                    (
                        b.extended_sweeps.get(3 * k + axis).map(|e| &e.sweep),
                        "uniform observer",
                        Stroke::Dashed,
                    ),
                ];
                for (sweep, which, stroke) in swept {
                    let Some(sweep) = sweep else { continue };
                    let last = sweep.scales.last().map_or(0.0, |r| math::log10(*r));
                    never.push((series.len(), unsettled(sweep)));
                    series.push(Series {
                        label: format!(
                            "{} axis {} {which} (swept to 1e{last:.0})",
                            p.section,
                            axis + 1
                        ),
                        points: points(sweep),
                        color,
                        stroke,
                        mark: Mark::LineAndDots,
                    });
                }
            }
            add_unsettled_rows(&mut series, &never);
            Panel {
                x_label: "log10 initial estimation error |χ₁(0)|".into(),
                y_label: format!("log10 time to |e| < {SWEEP_THRESHOLD} (s)"),
                series,
                vertical_lines: vec![],
                x_range: None,
                equal_aspect: false,
                note: Some(UNSETTLED_NOTE.into()),
            }
        })
        .collect();
    Figure {
        number: 18,
        heading: "Figure 18".into(),
        title: "Beyond the paper: observer convergence time against initial estimation error"
            .into(),
        panels,
    }
}
