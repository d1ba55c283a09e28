//! The figures of Section 5 (1–17), built from the recorded runs. Figures 2
//! and 11 are missing from the paper's text but implied (position tracking on
//! ISMC, velocity tracking errors on ISMC and FTDO-ISMC).

use std::collections::BTreeMap;
use std::path::Path;

use super::schema::{RunBounds, RunOutcome};
use crate::plot::Rgb;
use crate::plot::{write_figure, FigureError};

use crate::plot::{Figure, Panel, Series, BLUE, GREEN, ORANGE, PURPLE};
use crate::scenario::Preset;
use crate::sim::Trace;

/// A run as drawn: its trace, legend name and colour.
pub(crate) struct StyledTrace<'a> {
    /// The trace.
    pub trace: &'a Trace,
    /// Legend name.
    pub name: &'a str,
    /// Colour.
    pub color: Rgb,
}

const POSITION: [(&str, &str); 3] = [("x", "x (m)"), ("y", "y (m)"), ("φ", "φ (rad)")];
const VELOCITY: [(&str, &str); 3] = [("u", "u (m/s)"), ("v", "v (m/s)"), ("r", "r (rad/s)")];
const INPUT: [&str; 3] = ["τ₁ = F_u (N)", "τ₂ = F_v (N)", "τ₃ = F_r (N·m)"];

fn series(
    trace: &Trace,
    label: String,
    color: Rgb,
    dashed: bool,
    f: impl Fn(&crate::sim::Sample) -> f64,
) -> Series {
    Series::line(
        label,
        trace.samples.iter().map(|p| (p.t, f(p))).collect(),
        color,
        dashed,
    )
}

fn time_panel(
    y_label: &str,
    series: Vec<Series>,
    x_range: Option<(f64, f64)>,
    vertical_lines: Vec<(f64, String)>,
) -> Panel {
    Panel {
        x_label: "t (s)".into(),
        y_label: y_label.into(),
        series,
        vertical_lines,
        x_range,
        equal_aspect: false,
        note: None,
    }
}

/// Planar trajectory (x, y) of each run and of the desired trajectory.
pub(crate) fn planar(number: u8, title: &str, runs: &[StyledTrace]) -> Figure {
    let mut s: Vec<Series> = runs
        .iter()
        .map(|r| {
            let path = r.trace.samples.iter().map(|p| (p.eta[0], p.eta[1]));
            Series::line(r.name, path.collect(), r.color, false)
        })
        .collect();
    let desired = runs[0]
        .trace
        .samples
        .iter()
        .map(|p| (p.eta_d[0], p.eta_d[1]));
    s.push(Series::line(
        "desired",
        desired.collect(),
        Rgb(0, 0, 0),
        true,
    ));
    Figure {
        number,
        heading: format!("Figure {number}"),
        title: title.into(),
        panels: vec![Panel {
            x_label: "x (m)".into(),
            y_label: "y (m)".into(),
            series: s,
            vertical_lines: vec![],
            x_range: None,
            equal_aspect: true,
            note: None,
        }],
    }
}

fn tracking(
    number: u8,
    title: &str,
    runs: &[StyledTrace],
    names: [(&str, &str); 3],
    actual: fn(&crate::sim::Sample) -> [f64; 3],
    desired: fn(&crate::sim::Sample) -> [f64; 3],
) -> Figure {
    let panels = (0..3)
        .map(|i| {
            let mut s: Vec<Series> = runs
                .iter()
                .map(|r| {
                    series(
                        r.trace,
                        format!("{} {}", names[i].0, r.name),
                        r.color,
                        false,
                        |p| actual(p)[i],
                    )
                })
                .collect();
            s.push(series(
                runs[0].trace,
                format!("{}_d desired", names[i].0),
                Rgb(0, 0, 0),
                true,
                |p| desired(p)[i],
            ));
            time_panel(names[i].1, s, None, vec![])
        })
        .collect();
    Figure {
        number,
        heading: format!("Figure {number}"),
        title: title.into(),
        panels,
    }
}

/// Position tracking: x, y, φ against x_d, y_d, φ_d.
pub(crate) fn position(number: u8, title: &str, runs: &[StyledTrace]) -> Figure {
    tracking(
        number,
        title,
        runs,
        POSITION,
        |p| [p.eta[0], p.eta[1], p.eta[2]],
        |p| [p.eta_d[0], p.eta_d[1], p.eta_d[2]],
    )
}

/// Velocity tracking: u, v, r against u_d, v_d, r_d.
pub(crate) fn velocity(number: u8, title: &str, runs: &[StyledTrace]) -> Figure {
    tracking(
        number,
        title,
        runs,
        VELOCITY,
        |p| [p.nu[0], p.nu[1], p.nu[2]],
        |p| [p.nu_d[0], p.nu_d[1], p.nu_d[2]],
    )
}

fn errors(
    number: u8,
    title: &str,
    runs: &[StyledTrace],
    names: [(&str, &str); 3],
    bounds: &[(f64, String)],
    x_range: (f64, f64),
    f: fn(&crate::sim::Sample) -> [f64; 3],
) -> Figure {
    let panels = (0..3)
        .map(|i| {
            let s = runs
                .iter()
                .map(|r| {
                    series(
                        r.trace,
                        format!("{} − {}_d, {}", names[i].0, names[i].0, r.name),
                        r.color,
                        false,
                        |p| f(p)[i],
                    )
                })
                .collect();
            let (sym, unit) = names[i].1.split_once(' ').unwrap_or((names[i].1, ""));
            time_panel(
                &format!("{sym} − {sym}_d {unit}"),
                s,
                Some(x_range),
                bounds.to_vec(),
            )
        })
        .collect();
    Figure {
        number,
        heading: format!("Figure {number}"),
        title: title.into(),
        panels,
    }
}

/// Position tracking errors η − η_d, with the theoretical bounds as vertical lines.
pub(crate) fn position_errors(
    number: u8,
    title: &str,
    runs: &[StyledTrace],
    bounds: &[(f64, String)],
    x_range: (f64, f64),
) -> Figure {
    errors(number, title, runs, POSITION, bounds, x_range, |p| {
        [p.eta_e[0], p.eta_e[1], p.eta_e[2]]
    })
}

/// Velocity tracking errors ν − ν_d, with the theoretical bounds as vertical lines.
pub(crate) fn velocity_errors(
    number: u8,
    title: &str,
    runs: &[StyledTrace],
    bounds: &[(f64, String)],
    x_range: (f64, f64),
) -> Figure {
    errors(number, title, runs, VELOCITY, bounds, x_range, |p| {
        let e = p.nu - p.nu_d;
        [e[0], e[1], e[2]]
    })
}

/// The control input τ of one run.
pub(crate) fn input(number: u8, title: &str, run: &StyledTrace, x_range: (f64, f64)) -> Figure {
    let panels = (0..3)
        .map(|i| {
            time_panel(
                INPUT[i],
                vec![series(
                    run.trace,
                    format!("τ{} {}", i + 1, run.name),
                    run.color,
                    false,
                    |p| p.tau[i],
                )],
                Some(x_range),
                vec![],
            )
        })
        .collect();
    Figure {
        number,
        heading: format!("Figure {number}"),
        title: title.into(),
        panels,
    }
}

/// The estimated quantity (d or Φ) and its estimate, per axis.
pub(crate) fn estimate(
    number: u8,
    title: &str,
    run: &StyledTrace,
    symbol: &str,
    bounds: &[(f64, String)],
) -> Figure {
    let kind = run.trace.estimate_kind;
    let unit = ["(m/s²)", "(m/s²)", "(rad/s²)"];
    let panels = (0..3)
        .map(|i| {
            let truth = series(run.trace, format!("{symbol}{}", i + 1), GREEN, false, |p| {
                p.estimated_truth(kind).map(|v| v[i]).unwrap_or(f64::NAN)
            });
            let est = series(
                run.trace,
                format!("estimated {symbol}{}", i + 1),
                PURPLE,
                true,
                |p| p.controller.estimate()[i],
            );
            time_panel(
                &format!("{symbol}{} {}", i + 1, unit[i]),
                vec![truth, est],
                None,
                bounds.to_vec(),
            )
        })
        .collect();
    Figure {
        number,
        heading: format!("Figure {number}"),
        title: title.into(),
        panels,
    }
}

/// Default colours of the first and second run of a comparison.
pub(crate) const FIRST: Rgb = BLUE;
/// Second run colour.
pub(crate) const SECOND: Rgb = ORANGE;

/// Writes the paper's 17 figures of the Section 5 runs.
pub(crate) fn write_paper_figures(
    dir: &Path,
    runs: &BTreeMap<String, RunOutcome>,
) -> Result<(), FigureError> {
    let get = |n: &str| {
        runs.get(n).ok_or_else(|| FigureError {
            path: dir.to_path_buf(),
            message: format!("the figures of Section 5 need run {n}, which was not run"),
        })
    };
    let (c1, c2, dist, ftdo, ftuo) = (
        get(Preset::IsmcCase1.name())?,
        get(Preset::IsmcCase2.name())?,
        get(Preset::IsmcDisturbed.name())?,
        get(Preset::FtdoIsmc.name())?,
        get(Preset::FtuoIsmc.name())?,
    );
    fn dr<'a>(r: &'a RunOutcome, name: &'a str, color: Rgb) -> StyledTrace<'a> {
        StyledTrace {
            trace: &r.trace,
            name,
            color,
        }
    }
    let tf = |r: &RunOutcome| -> Vec<(f64, String)> {
        match r.summary.bounds.total {
            Some(t) => vec![
                (t, total_bound_label(&r.summary.bounds, t)),
                (
                    r.summary.bounds.reaching,
                    format!("T₀ = {:.2} s", r.summary.bounds.reaching),
                ),
            ],
            None => vec![(
                r.summary.bounds.reaching + r.summary.bounds.lemma1,
                format!(
                    "T₁ + t_f = {:.2} s (t₁ undefined, γ ≤ 1)",
                    r.summary.bounds.reaching + r.summary.bounds.lemma1
                ),
            )],
        }
    };
    let window = (0.0, 15.0);
    let figs = vec![
        planar(
            1,
            "Planar trajectory tracking on ISMC",
            &[dr(c1, "ISMC", FIRST)],
        ),
        position(2, "Position tracking on ISMC", &[dr(c1, "ISMC", FIRST)]),
        velocity(3, "Velocity tracking on ISMC", &[dr(c1, "ISMC", FIRST)]),
        position_errors(
            4,
            "Position tracking errors on ISMC with different conditions",
            &[dr(c1, "case 1", FIRST), dr(c2, "case 2", SECOND)],
            &tf(c1),
            window,
        ),
        velocity_errors(
            5,
            "Velocity tracking errors on ISMC with different conditions",
            &[dr(c1, "case 1", FIRST), dr(c2, "case 2", SECOND)],
            &tf(c1),
            window,
        ),
        input(6, "Control input on ISMC", &dr(c1, "ISMC", FIRST), window),
        planar(
            7,
            "Planar trajectory tracking on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
        ),
        position(
            8,
            "Position tracking on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
        ),
        velocity(
            9,
            "Velocity tracking on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
        ),
        position_errors(
            10,
            "Position tracking errors on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
            &tf(ftdo),
            window,
        ),
        velocity_errors(
            11,
            "Velocity tracking errors on ISMC and FTDO-ISMC",
            &[dr(dist, "ISMC", FIRST), dr(ftdo, "FTDO-ISMC", SECOND)],
            &tf(ftdo),
            window,
        ),
        estimate(
            12,
            "External disturbances and their estimations on FTDO-ISMC",
            &dr(ftdo, "FTDO-ISMC", SECOND),
            "d",
            &[],
        ),
        input(
            13,
            "Control input under FTDO-ISMC",
            &dr(ftdo, "FTDO-ISMC", SECOND),
            window,
        ),
        planar(
            14,
            "Planar trajectory tracking",
            &[dr(ftuo, "FTUO-ISMC", FIRST)],
        ),
        position(
            15,
            "Position tracking on FTUO-ISMC",
            &[dr(ftuo, "FTUO-ISMC", FIRST)],
        ),
        velocity(
            16,
            "Velocity tracking on FTUO-ISMC",
            &[dr(ftuo, "FTUO-ISMC", FIRST)],
        ),
        estimate(
            17,
            "Unknown disturbance and its estimation on FTUO-ISMC",
            &dr(ftuo, "FTUO-ISMC", FIRST),
            "Φ",
            &[],
        ),
    ];
    for f in &figs {
        write_figure(dir, f)?;
    }
    Ok(())
}

/// The legend text of a run's whole-time bound: T_f1 = T₀ + t_f of
/// Theorem 1, or T_f = t_obs + T₀ + t_f where an observer's time adds to it.
pub(crate) fn total_bound_label(bounds: &RunBounds, total: f64) -> String {
    if bounds.observer.is_some() {
        format!("T_f = t_obs + T₀ + t_f = {total:.2} s")
    } else {
        format!("T_f1 = T₀ + t_f = {total:.2} s")
    }
}
