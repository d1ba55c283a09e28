//! Command-line front end of asv-fixed-time: parses arguments, calls the
//! library, prints progress and errors.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use asv_fixed_time::report;
use asv_fixed_time::scenario::{Scenario, SECTION5_RUNS};

const USAGE: &str = "usage:
  asv-fixed-time reproduce [--out DIR]            run Section 5 (5 runs), write traces/, figures/, report.md, summary.json (default DIR: out)
  asv-fixed-time simulate SCENARIO.toml --out DIR run one scenario file and write the same outputs
  asv-fixed-time presets --out DIR                write the five Section 5 scenario files";

fn out_dir(args: &[String]) -> Result<Option<PathBuf>, String> {
    match args.iter().position(|a| a == "--out") {
        None => Ok(None),
        Some(i) => args
            .get(i + 1)
            .map(|d| Some(PathBuf::from(d)))
            .ok_or_else(|| "--out needs a directory".to_string()),
    }
}

fn progress(start: Instant) -> impl FnMut(&str) {
    move |msg: &str| eprintln!("[{:6.2} s] {msg}", start.elapsed().as_secs_f64())
}

fn run(args: &[String]) -> Result<(), String> {
    let start = Instant::now();
    match args.first().map(String::as_str) {
        Some("reproduce") => {
            let out = out_dir(args)?.unwrap_or_else(|| PathBuf::from("out"));
            let summary =
                report::reproduce(&out, &mut progress(start)).map_err(|e| e.to_string())?;
            for c in &summary.claims {
                eprintln!("  {:<14} {}", c.verdict, c.claim);
            }
            eprintln!(
                "wrote {} in {:.1} s",
                out.display(),
                start.elapsed().as_secs_f64()
            );
            Ok(())
        }
        Some("simulate") => {
            let file = args
                .get(1)
                .filter(|a| !a.starts_with("--"))
                .ok_or("simulate needs a scenario file")?;
            let out = out_dir(args)?.ok_or("simulate needs --out DIR")?;
            let text = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
            let scenario = Scenario::from_toml(&text).map_err(|e| format!("{file}: {e}"))?;
            report::simulate(&scenario, &out, &mut progress(start)).map_err(|e| e.to_string())?;
            eprintln!(
                "wrote {} in {:.1} s",
                out.display(),
                start.elapsed().as_secs_f64()
            );
            Ok(())
        }
        Some("presets") => {
            let out = out_dir(args)?.ok_or("presets needs --out DIR")?;
            std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
            for name in SECTION5_RUNS {
                let path = out.join(format!("{name}.toml"));
                let text = format!(
                    "# Section 5 preset `{name}` of Cui & Sun (2020); see docs/errata.md#r3.\n{}",
                    Scenario::preset(name).expect("preset").to_toml()
                );
                std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            }
            Ok(())
        }
        Some("--help") | Some("-h") | Some("help") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => Err(USAGE.to_string()),
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
