//! The layers point one way (docs/architecture.md), across both crates:
//! every module a source file names — `crate::<module>`, `super::…` resolved
//! to the module it reaches, in code and in doc links — belongs to a lower
//! layer than the file's own module; inside a folder module, the files'
//! imports of each other form no cycle; the no_std core
//! (crates/asv-fixed-time-core) names neither std nor the root crate. A new
//! upward import, a `super::` that climbs a layer, a cycle between two
//! files of one module or a std path in the core fails here with the file
//! and the line. Also: no code file over 500 lines. The scanner itself:
//! tests/import_scan.rs.

use std::path::{Path, PathBuf};

use crate::import_scan::{cycles, reexports_of, scan_file, scan_workspace, Scan};

/// Bottom to top; a module may use only modules of lower layers. Layers
/// 0–5 are the core crate, the rest the root crate.
const LAYERS: [&[&str]; 11] = [
    &["error", "scalar", "ode"],
    &["geometry"],
    &["vessel"],
    &["transform"],
    &["reference", "disturbance"],
    &["control"],
    // `plot` and `page` are leaves: figures as data and their drawing, the
    // HTML pages' frame; nothing of ours.
    &["sim", "plot", "page"],
    &["analysis"],
    &["decades"],
    &["scenario"],
    // Siblings: the Section 5 report and the studies share no code.
    &["report", "studies"],
];

/// The layers the core crate holds.
pub(crate) const CORE_LAYERS: usize = 6;

pub(crate) fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

#[test]
fn every_module_imports_only_from_the_layers_below_it() {
    let scan = scan_workspace();
    assert!(
        scan.checked > 200,
        "only {} references seen: is the scan broken?",
        scan.checked
    );
    assert!(scan.violations.is_empty(), "{}", scan.violations.join("\n"));
}

#[test]
fn a_planted_super_import_that_climbs_a_layer_fails() {
    // A file of `sim` (layer 6) that reaches the report (layer 10) through
    // `super::`, a core file that names std, and two report files that
    // import each other: each must be reported.
    let mut scan = Scan::default();
    scan_file(
        "src",
        Path::new("sim/planted.rs"),
        "use super::super::report::markdown;\n",
        false,
        &mut scan,
    );
    scan_file(
        "src",
        Path::new("analysis/bounds.rs"),
        "use super::super::studies::Study;\n",
        false,
        &mut scan,
    );
    scan_file(
        "core",
        Path::new("control/planted.rs"),
        "use std::vec::Vec;\n",
        true,
        &mut scan,
    );
    scan_file(
        "src",
        Path::new("report/a.rs"),
        "use super::b::X;\n",
        false,
        &mut scan,
    );
    scan_file(
        "src",
        Path::new("report/b.rs"),
        "use crate::report::a::Y;\n",
        false,
        &mut scan,
    );
    // A group over several lines hides nothing.
    let grouped = "use super::super::{\n    control::Ismc,\n    studies::Study,\n};\n";
    scan_file(
        "src",
        Path::new("sim/grouped.rs"),
        grouped,
        false,
        &mut scan,
    );
    let alloc = "extern crate alloc;\n";
    scan_file(
        "core",
        Path::new("vessel/planted.rs"),
        alloc,
        true,
        &mut scan,
    );
    // A bare sibling path through the parent's glob, in a circle with an
    // import back: reported as a cycle too.
    scan.children.insert(
        "src/studies".into(),
        ["kinds", "run"].map(String::from).into_iter().collect(),
    );
    scan_file(
        "src",
        Path::new("studies/run.rs"),
        "use super::*;\nfn f(k: &dyn kinds::StudyKind) {}\n",
        false,
        &mut scan,
    );
    scan_file(
        "src",
        Path::new("studies/kinds/mod.rs"),
        "use super::run::Row;\n",
        false,
        &mut scan,
    );
    assert_eq!(
        cycles(&scan.siblings["src/studies"]),
        ["kinds -> run", "run -> kinds"]
    );
    let report_cycles = cycles(&scan.siblings["src/report"]);
    assert_eq!(scan.violations.len(), 5, "{:?}", scan.violations);
    assert!(
        scan.violations[0].contains("sim (layer 6) uses report (layer 10)"),
        "{:?}",
        scan.violations
    );
    assert!(scan.violations[1].contains("analysis (layer 7) uses studies (layer 10)"));
    assert!(scan.violations[2].contains("names std::"));
    assert!(scan.violations[3].contains("sim/grouped.rs:1: sim (layer 6) uses studies (layer 10)"));
    assert!(scan.violations[4].contains("names extern crate alloc"));
    assert_eq!(report_cycles, ["a -> b", "b -> a"]);
    // Through an item the module's mod.rs re-exports from a file.
    let map = reexports_of("pub mod a;\npub use a::{Options, run as go};\npub use b::*;\n");
    assert_eq!(map.get("Options").map(String::as_str), Some("a"));
    assert_eq!(map.get("go").map(String::as_str), Some("a"));
    assert_eq!(map.len(), 2);
    // A path into no module of either crate is reported, not skipped.
    let mut unknown = Scan::default();
    let nowhere = "use crate::nonesuch::X;\n";
    scan_file(
        "src",
        Path::new("analysis/bounds.rs"),
        nowhere,
        false,
        &mut unknown,
    );
    assert_eq!(unknown.violations.len(), 1, "{:?}", unknown.violations);
    assert!(unknown.violations[0].contains("nonesuch is in no layer"));
    // Siblings on one layer cannot use each other: the report and the
    // studies, the plotting leaf and the simulator.
    let mut siblings = Scan::default();
    let sweep_in_report = "use crate::studies::Study;\n";
    scan_file(
        "src",
        Path::new("report/output.rs"),
        sweep_in_report,
        false,
        &mut siblings,
    );
    let sim_in_plot = "use crate::sim::Trace;\n";
    scan_file(
        "src",
        Path::new("plot/mod.rs"),
        sim_in_plot,
        false,
        &mut siblings,
    );
    assert_eq!(siblings.violations.len(), 2, "{:?}", siblings.violations);
    assert!(siblings.violations[0].contains("report (layer 10) uses studies (layer 10)"));
    assert!(siblings.violations[1].contains("plot (layer 6) uses sim (layer 6)"));
    // Downward and sideways-within-a-module imports pass.
    let mut ok = Scan::default();
    scan_file(
        "src",
        Path::new("sim/planted.rs"),
        "use super::signals::x; use crate::control::Ismc;\n",
        false,
        &mut ok,
    );
    let group = "use super::{b::X, schema::{Y, Z}};\n";
    scan_file("src", Path::new("report/c.rs"), group, false, &mut ok);
    assert_eq!(ok.siblings["src/report"].len(), 2, "{:?}", ok.siblings);
    assert!(ok.violations.is_empty(), "{:?}", ok.violations);
}

#[test]
fn every_module_of_the_crate_roots_is_in_a_layer() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let core = std::fs::read_to_string(root.join("crates/asv-fixed-time-core/src/lib.rs")).unwrap();
    let lib = std::fs::read_to_string(root.join("src/lib.rs")).unwrap();
    let declared = |text: &str| -> Vec<String> {
        text.lines()
            .filter_map(|l| {
                l.strip_prefix("pub mod ")
                    .or_else(|| l.strip_prefix("pub(crate) mod "))
            })
            .map(|l| l.trim_end_matches(';').to_string())
            .collect()
    };
    let core_modules = declared(&core);
    let group = lib
        .split("pub use asv_fixed_time_core::{")
        .nth(1)
        .and_then(|g| g.split('}').next())
        .expect("src/lib.rs re-exports the core with `pub use asv_fixed_time_core::{...}`");
    let reexported: Vec<String> = group.split(',').map(|m| m.trim().to_string()).collect();
    let root_modules = declared(&lib);
    for (i, l) in LAYERS.iter().enumerate() {
        for m in l.iter() {
            let (modules, which) = if i < CORE_LAYERS {
                (&core_modules, "the core")
            } else {
                (&root_modules, "the root crate")
            };
            assert!(
                modules.iter().any(|x| x == m),
                "layer {i} names {m}, which {which} does not declare"
            );
            // The root re-exports every core module at its old path.
            if i < CORE_LAYERS {
                assert!(
                    reexported.contains(&m.to_string()),
                    "src/lib.rs does not re-export {m}"
                );
            }
        }
    }
    for m in core_modules.iter().chain(&root_modules) {
        assert!(layer(m).is_some(), "module {m} is in no layer");
    }
}

/// The code files of the repository, with their line counts: Rust, Python,
/// C and shell sources and `.ci/run`, outside build output and caches.
/// Prose (Markdown) and data (CSV, JSON, snapshots, TOML) are not code.
fn code_files(dir: &Path, out: &mut Vec<(PathBuf, usize)>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            let skipped = ["target", "out", "__pycache__"].contains(&name.as_str())
                || name.starts_with("mutants.out")
                || (name.starts_with('.') && name != ".ci");
            if !skipped {
                code_files(&path, out);
            }
        } else if ["rs", "py", "c", "h", "sh"]
            .iter()
            .any(|e| path.extension().is_some_and(|x| x == *e))
            || path.ends_with(".ci/run")
        {
            let text = std::fs::read_to_string(&path).unwrap();
            out.push((path, text.lines().count()));
        }
    }
}

/// No code file over 500 lines (one job per file). Also checks that the walk
/// reaches each kind of file it must see: a test file, the SymPy entry, the
/// C header and `.ci/run` (a walk that skipped a folder or a kind would
/// otherwise pass by seeing less).
#[test]
fn no_code_file_is_over_500_lines() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    code_files(root, &mut files);
    for must in [
        "tests/architecture.rs",
        "verification/derivations.py",
        "bindings/c/include/asv_fixed_time.h",
        ".ci/run",
    ] {
        assert!(
            files.iter().any(|(p, _)| p.ends_with(must)),
            "the walk missed {must}"
        );
    }
    let long: Vec<String> = files
        .iter()
        .filter(|(_, n)| *n > 500)
        .map(|(p, n)| format!("{} ({n} lines)", p.strip_prefix(root).unwrap().display()))
        .collect();
    assert!(long.is_empty(), "over 500 lines: {long:?}");
}

/// `plot` and `page` are leaves: figures as plain data and their drawing,
/// the HTML pages' frame, nothing of this crate or the core. Their layer
/// (beside `sim`) would let them import the core's modules; this reads
/// every file of `src/plot` and `src/page` for a path into another module.
/// Checked by hand: a `use crate::control::Ismc;` planted in
/// `src/plot/mod.rs`, or a `use crate::sim::Trace;` in `src/page/chart.rs`,
/// fails it.
#[test]
fn the_leaf_modules_import_nothing_of_ours() {
    for (leaf, least) in [("plot", 2), ("page", 2)] {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join(leaf);
        let mut files = 0;
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().and_then(|e| e.to_str()) != Some("rs") {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            for (n, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                let outside = code.contains("crate::") && !code.contains(&format!("crate::{leaf}"))
                    || code.contains("asv_fixed_time")
                    || code.contains("super::super");
                assert!(!outside, "{}:{}: {line}", path.display(), n + 1);
            }
            files += 1;
        }
        assert!(files >= least, "src/{leaf} holds {files} Rust files");
    }
}
