//! Command-line front end of asv-fixed-time: parses arguments (clap), calls
//! the library, shows progress (indicatif) and prints errors with their
//! causes (anyhow). Bad arguments exit with code 2 and a usage message;
//! failures of a run or a file exit with code 1.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use asv_fixed_time::report::{self, ReportOptions};
use asv_fixed_time::scenario::{Scenario, SECTION5_RUNS, UNIFORM_OBSERVER_RUNS};
use asv_fixed_time::studies::Study;
use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Fixed-time trajectory tracking of a surface vessel (Cui & Sun, Complexity
/// 2020), reproduced and verified.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    /// No progress display (it is also hidden when stderr is not a terminal).
    #[arg(long, short, global = true)]
    quiet: bool,
    /// Print the wall time of each phase on stderr at the end.
    #[arg(long, global = true)]
    timings: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run Section 5 (five runs, sweeps, certificates) and write traces/,
    /// figures/, report.md, report.html and summary.json.
    Reproduce {
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "out")]
        out: PathBuf,
        /// Step levels of the observer runs' step study, h … h/2^(N−1)
        /// (3 to 7; default 5, to h/16). Fewer levels run faster and show
        /// fewer orders.
        #[arg(long, value_name = "N", value_parser = step_levels)]
        step_levels: Option<ReportOptions>,
    },
    /// Run one scenario file and write the same outputs for it.
    Simulate {
        /// The scenario file (TOML; see scenarios/ for the presets).
        scenario: PathBuf,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// As for `reproduce`.
        #[arg(long, value_name = "N", value_parser = step_levels)]
        step_levels: Option<ReportOptions>,
    },
    /// Run a study (many closed-loop runs in parallel): a study file or a
    /// preset (see --preset). Writes STUDY.csv (one row per run),
    /// STUDY-figures/ and the study's page STUDY-report.html, STUDY the
    /// study's kind (two studies of one kind overwrite each other's files).
    Sweep {
        /// The study file (TOML; see studies/ for the presets).
        #[arg(required_unless_present = "preset", conflicts_with = "preset")]
        study: Option<PathBuf>,
        /// A preset study by name.
        #[arg(long, value_parser = clap::builder::PossibleValuesParser::new(asv_fixed_time::studies::PRESETS))]
        preset: Option<String>,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Write the five Section 5 scenario files and the two uniform-observer runs.
    Presets {
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
}

/// `--step-levels N`: a whole number the report accepts.
fn step_levels(text: &str) -> Result<ReportOptions, String> {
    let n: usize = text
        .parse()
        .map_err(|e| format!("not a whole number: {e}"))?;
    ReportOptions::with_step_levels(n).map_err(|e| e.to_string())
}

/// A spinner on stderr showing the current phase and the elapsed time;
/// hidden with `--quiet` or when stderr is not a terminal.
fn spinner(quiet: bool) -> ProgressBar {
    let bar = ProgressBar::new_spinner();
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {msg}")
            .expect("a valid template"),
    );
    bar.enable_steady_tick(Duration::from_millis(120));
    bar
}

fn write_presets(out: &Path) -> Result<()> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    for name in SECTION5_RUNS.iter().chain(&UNIFORM_OBSERVER_RUNS) {
        let path = out.join(format!("{name}.toml"));
        let scenario = Scenario::preset(name).with_context(|| format!("preset {name}"))?;
        let origin = if SECTION5_RUNS.contains(name) {
            "Section 5 preset"
        } else {
            "Beyond the paper: the Section 5 run with the uniform observer,"
        };
        let text = format!(
            "# {origin} `{name}` of Cui & Sun (2020); see docs/errata.md#r3.\n{}",
            scenario.to_toml()
        );
        std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}

fn run(cli: Cli) -> Result<()> {
    let start = Instant::now();
    let bar = spinner(cli.quiet);
    // Each phase's message and when it began, for --timings.
    let mut phases: Vec<(String, Instant)> = Vec::new();
    let mut progress = |msg: &str| {
        phases.push((msg.to_string(), Instant::now()));
        bar.set_message(msg.to_string());
    };
    match cli.command {
        Command::Reproduce { out, step_levels } => {
            let summary = report::reproduce(&out, &step_levels.unwrap_or_default(), &mut progress)?;
            bar.finish_and_clear();
            for c in &summary.claims {
                eprintln!("  {:<14} {}", c.verdict, c.claim);
            }
            eprintln!(
                "wrote {} in {:.1} s",
                out.display(),
                start.elapsed().as_secs_f64()
            );
        }
        Command::Simulate {
            scenario,
            out,
            step_levels,
        } => {
            let text = std::fs::read_to_string(&scenario)
                .with_context(|| format!("reading {}", scenario.display()))?;
            let parsed = Scenario::from_toml(&text)
                .with_context(|| format!("scenario file {}", scenario.display()))?;
            report::simulate(
                &parsed,
                &out,
                &step_levels.unwrap_or_default(),
                &mut progress,
            )?;
            bar.finish_and_clear();
            eprintln!(
                "wrote {} in {:.1} s",
                out.display(),
                start.elapsed().as_secs_f64()
            );
        }
        Command::Sweep { study, preset, out } => {
            let study = match (study, preset) {
                (Some(path), _) => {
                    let text = std::fs::read_to_string(&path)
                        .with_context(|| format!("reading {}", path.display()))?;
                    Study::from_toml(&text)
                        .with_context(|| format!("study file {}", path.display()))?
                }
                (None, Some(name)) => {
                    Study::preset(&name).with_context(|| format!("no preset study named {name}"))?
                }
                (None, None) => unreachable!("clap requires a study or a preset"),
            };
            progress(&format!("sweep {}", study.name()));
            bar.finish_and_clear();
            let runs = study.points()?.len() as u64;
            let progress_bar = ProgressBar::new(runs);
            if cli.quiet {
                progress_bar.set_draw_target(ProgressDrawTarget::hidden());
            }
            progress_bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} runs [{elapsed_precise}, eta {eta}]",
                )
                .expect("a valid template"),
            );
            let rows = asv_fixed_time::studies::sweep(&study, &out, &|| progress_bar.inc(1))?;
            progress_bar.finish_and_clear();
            let diverged = rows.iter().filter(|r| r.diverged_at.is_some()).count();
            eprintln!(
                "wrote {} ({} runs, {} diverged) in {:.1} s",
                out.display(),
                rows.len(),
                diverged,
                start.elapsed().as_secs_f64()
            );
        }
        Command::Presets { out } => {
            write_presets(&out)?;
            bar.finish_and_clear();
        }
    }
    if cli.timings {
        let end = Instant::now();
        for (k, (msg, began)) in phases.iter().enumerate() {
            let until = phases.get(k + 1).map_or(end, |p| p.1);
            eprintln!("{:>8.3} s  {msg}", (until - *began).as_secs_f64());
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    // clap prints usage and exits with code 2 on a bad argument, 0 on --help.
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
