//! The layers point one way (docs/architecture.md), across both crates:
//! every module a source file names — `crate::<module>`, `super::…` resolved
//! to the module it reaches, in code and in doc links — belongs to a lower
//! layer than the file's own module; inside a folder module, the files'
//! imports of each other form no cycle; the no_std core
//! (crates/asv-fixed-time-core) names neither std nor the root crate. A new
//! upward import, a `super::` that climbs a layer, a cycle between two
//! files of one module or a std path in the core fails here with the file
//! and the line.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Bottom to top; a module may use only modules of lower layers. Layers
/// 0–5 are the core crate, the rest the root crate.
const LAYERS: [&[&str]; 12] = [
    &["error", "scalar", "ode"],
    &["geometry"],
    &["vessel"],
    &["transform"],
    &["reference", "disturbance"],
    &["control"],
    &["sim"],
    &["analysis"],
    &["growth"],
    &["scenario"],
    &["report"],
    &["sweep"],
];

/// The layers the core crate holds.
const CORE_LAYERS: usize = 6;

fn layer(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The module path of a file relative to its crate's `src/`:
/// `a.rs` → [a], `a/mod.rs` → [a], `a/b.rs` → [a, b].
fn module_path(relative: &Path) -> Vec<String> {
    let mut parts: Vec<String> = relative
        .components()
        .map(|c| {
            c.as_os_str()
                .to_string_lossy()
                .trim_end_matches(".rs")
                .to_string()
        })
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

fn ident_at(text: &str) -> String {
    text.chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// The paths a `use` group `{a, b::c, d::{e, f}}` names, each as its first
/// two segments (`rest` starts after the `{`).
fn group_items(rest: &str) -> Vec<Vec<String>> {
    let mut items = Vec::new();
    let mut depth = 0;
    let mut start = 0;
    for (i, c) in rest.char_indices() {
        match c {
            '{' => depth += 1,
            '}' if depth == 0 => {
                items.push(&rest[start..i]);
                break;
            }
            '}' => depth -= 1,
            ',' if depth == 0 => {
                items.push(&rest[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    items
        .into_iter()
        .map(str::trim)
        .filter(|i| !i.is_empty())
        .map(|item| {
            let first = ident_at(item);
            let mut path = vec![first.clone()];
            if let Some(after) = item[first.len()..].strip_prefix("::") {
                path.push(ident_at(after));
            }
            path
        })
        .collect()
}

/// The paths `text` (the rest of a line after `crate::` or the `super::`
/// chain) names, relative to `base`: one path, or one per item of a group.
fn paths_after(base: Vec<String>, text: &str) -> Vec<Vec<String>> {
    if let Some(group) = text.strip_prefix('{') {
        return group_items(group)
            .into_iter()
            .map(|p| base.iter().cloned().chain(p).take(base.len() + 2).collect())
            .collect();
    }
    let first = ident_at(text);
    let mut path = base;
    path.push(first.clone());
    if let Some(after) = text[first.len()..].strip_prefix("::") {
        path.push(ident_at(after));
    }
    vec![path]
}

/// Every module path a statement reaches through `crate::` or `super::`,
/// as absolute paths from the crate root (two segments below the base).
fn references(own: &[String], line: &str) -> Vec<Vec<String>> {
    let mut found = Vec::new();
    let bytes = line.as_bytes();
    let after_ident =
        |pos: usize| pos > 0 && (bytes[pos - 1].is_ascii_alphanumeric() || bytes[pos - 1] == b'_');
    for (pos, _) in line.match_indices("crate::") {
        // `$crate::` in a macro is the crate itself too.
        if after_ident(pos) {
            continue;
        }
        found.extend(paths_after(Vec::new(), &line[pos + "crate::".len()..]));
    }
    for (pos, _) in line.match_indices("super::") {
        // Count only the first `super` of a chain `super::super::x`.
        if pos >= 2 && bytes[pos - 2..pos] == *b"::" || after_ident(pos) {
            continue;
        }
        let mut rest = &line[pos..];
        let mut base = own.to_vec();
        while let Some(r) = rest.strip_prefix("super::") {
            base.pop();
            rest = r;
        }
        found.extend(paths_after(base, rest));
    }
    found
}

/// The file's text with each `use` statement on one line (a group over
/// several lines joined), each line kept with its 1-based number.
fn statements(text: &str) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    let mut open: Option<(usize, String)> = None;
    for (n, line) in text.lines().enumerate() {
        if let Some((start, mut joined)) = open.take() {
            joined.push(' ');
            joined.push_str(line.trim());
            if line.contains(';') {
                out.push((start, joined));
            } else {
                open = Some((start, joined));
            }
            continue;
        }
        let t = line.trim_start();
        let is_use =
            t.starts_with("use ") || t.starts_with("pub use ") || t.starts_with("pub(crate) use ");
        if is_use && !line.contains(';') {
            open = Some((n + 1, line.to_string()));
        } else {
            out.push((n + 1, line.to_string()));
        }
    }
    out.extend(open);
    out
}

/// What the scan of one crate found: violations and references checked.
#[derive(Default)]
struct Scan {
    violations: Vec<String>,
    checked: usize,
    /// Per folder module, its files' imports of each other.
    siblings: BTreeMap<String, BTreeSet<(String, String)>>,
    /// Per folder module, the items its mod.rs re-exports and their file.
    reexports: BTreeMap<String, BTreeMap<String, String>>,
    /// Per folder module, the names of its files' modules: a file with
    /// `use super::*;` reaches a sibling by its bare name (`kinds::X`).
    children: BTreeMap<String, BTreeSet<String>>,
}

/// `pub use file::{A, B};` and `pub use file::A;` of a mod.rs: item → file.
fn reexports_of(text: &str) -> BTreeMap<String, String> {
    let mut map = BTreeMap::new();
    for statement in text.split(';') {
        let Some(rest) = statement.trim_start().strip_prefix("pub use ") else {
            continue;
        };
        let file = ident_at(rest);
        let Some(items) = rest[file.len()..].strip_prefix("::") else {
            continue;
        };
        let items = items.trim().trim_start_matches('{').trim_end_matches('}');
        for item in items
            .split(',')
            .map(str::trim)
            .filter(|i| !i.is_empty() && *i != "*")
        {
            let name = item.rsplit(" as ").next().unwrap_or(item);
            map.insert(ident_at(name), file.clone());
        }
    }
    map
}

fn scan_file(crate_name: &str, relative: &Path, text: &str, core: bool, scan: &mut Scan) {
    let own = module_path(relative);
    let top = own[0].clone();
    if top == "lib" || top == "main" {
        return; // the crate roots and the CLI sit above every layer
    }
    if own.len() == 1 && relative.ends_with("mod.rs") {
        scan.reexports
            .insert(format!("{crate_name}/{top}"), reexports_of(text));
    }
    let Some(own_layer) = layer(&top) else {
        scan.violations.push(format!(
            "{crate_name}/{}: {top} is in no layer",
            relative.display()
        ));
        return;
    };
    if core != (own_layer < CORE_LAYERS) {
        scan.violations.push(format!(
            "{crate_name}/{}: {top} (layer {own_layer}) is in the wrong crate",
            relative.display()
        ));
    }
    // Through the parent's glob (`use super::*;`) a file names a sibling
    // module by its bare name: `kinds::StudyKind`.
    let glob = own.len() > 1 && text.contains("use super::*;");
    let siblings: Vec<String> = match (glob, scan.children.get(&format!("{crate_name}/{top}"))) {
        (true, Some(c)) => c.iter().filter(|c| **c != own[1]).cloned().collect(),
        _ => Vec::new(),
    };
    for (n, line) in statements(text) {
        let line = line.as_str();
        let at = format!("{crate_name}/{}:{n}", relative.display());
        if glob && !line.trim_start().starts_with("//") {
            for sibling in &siblings {
                let bare = format!("{sibling}::");
                let named = line.match_indices(&bare).any(|(p, _)| {
                    p == 0 || {
                        let b = line.as_bytes()[p - 1];
                        !(b.is_ascii_alphanumeric() || b == b'_' || b == b':')
                    }
                });
                if named {
                    scan.siblings
                        .entry(format!("{crate_name}/{top}"))
                        .or_default()
                        .insert((own[1].clone(), sibling.clone()));
                }
            }
        }
        if core && !line.trim_start().starts_with("//") {
            for bad in [
                "std::",
                "asv_fixed_time::",
                "alloc::",
                "extern crate std",
                "extern crate alloc",
            ] {
                let hit = line.match_indices(bad).any(|(p, _)| {
                    p == 0
                        || !line.as_bytes()[p - 1].is_ascii_alphanumeric()
                            && line.as_bytes()[p - 1] != b'_'
                });
                if hit {
                    scan.violations
                        .push(format!("{at}: the no_std core names {bad}"));
                }
            }
        }
        for path in references(&own, line) {
            let Some(target) = path.first().filter(|t| !t.is_empty()) else {
                continue;
            };
            scan.checked += 1;
            if *target == top {
                if own.len() > 1 {
                    if let Some(sibling) = path.get(1).filter(|s| !s.is_empty() && **s != own[1]) {
                        scan.siblings
                            .entry(format!("{crate_name}/{top}"))
                            .or_default()
                            .insert((own[1].clone(), sibling.clone()));
                    }
                }
                continue;
            }
            match layer(target) {
                Some(l) if l < own_layer => {}
                Some(l) => scan.violations.push(format!(
                    "{at}: {top} (layer {own_layer}) uses {target} (layer {l})"
                )),
                None => scan
                    .violations
                    .push(format!("{at}: {target} is in no layer")),
            }
        }
    }
}

/// The cycles among the files of one folder module (edges `from → to`).
fn cycles(edges: &BTreeSet<(String, String)>) -> Vec<String> {
    fn reach(
        from: &str,
        to: &str,
        edges: &BTreeSet<(String, String)>,
        seen: &mut BTreeSet<String>,
    ) -> bool {
        edges
            .iter()
            .filter(|(a, _)| a == from)
            .any(|(_, b)| b == to || (seen.insert(b.clone()) && reach(b, to, edges, seen)))
    }
    edges
        .iter()
        .filter(|(a, b)| reach(b, a, edges, &mut BTreeSet::new()))
        .map(|(a, b)| format!("{a} -> {b}"))
        .collect()
}

fn scan_crate(crate_name: &str, src: &Path, core: bool, scan: &mut Scan) {
    let mut files = Vec::new();
    sources(src, &mut files);
    for file in &files {
        let module = module_path(file.strip_prefix(src).unwrap());
        if module.len() > 1 {
            scan.children
                .entry(format!("{crate_name}/{}", module[0]))
                .or_default()
                .insert(module[1].clone());
        }
    }
    for file in &files {
        let relative = file.strip_prefix(src).unwrap();
        let text = std::fs::read_to_string(file).unwrap();
        scan_file(crate_name, relative, &text, core, scan);
    }
}

fn scan_workspace() -> Scan {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scan = Scan::default();
    scan_crate("src", &root.join("src"), false, &mut scan);
    scan_crate(
        "crates/asv-fixed-time-core/src",
        &root.join("crates/asv-fixed-time-core/src"),
        true,
        &mut scan,
    );
    for (module, edges) in &scan.siblings {
        // An item the folder's mod.rs re-exports stands for its file.
        let files = scan.reexports.get(module).cloned().unwrap_or_default();
        let edges: BTreeSet<(String, String)> = edges
            .iter()
            .map(|(a, b)| {
                (
                    a.clone(),
                    files.get(b).cloned().unwrap_or_else(|| b.clone()),
                )
            })
            .filter(|(a, b)| a != b)
            .collect();
        for cycle in cycles(&edges) {
            scan.violations
                .push(format!("{module}: the files import each other: {cycle}"));
        }
    }
    scan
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
        "use super::super::sweep::Study;\n",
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
    let grouped = "use super::super::{\n    control::Ismc,\n    sweep::Study,\n};\n";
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
        "src/sweep".into(),
        ["kinds", "run"].map(String::from).into_iter().collect(),
    );
    scan_file(
        "src",
        Path::new("sweep/run.rs"),
        "use super::*;\nfn f(k: &dyn kinds::StudyKind) {}\n",
        false,
        &mut scan,
    );
    scan_file(
        "src",
        Path::new("sweep/kinds/mod.rs"),
        "use super::run::Row;\n",
        false,
        &mut scan,
    );
    assert_eq!(
        cycles(&scan.siblings["src/sweep"]),
        ["kinds -> run", "run -> kinds"]
    );
    let report_cycles = cycles(&scan.siblings["src/report"]);
    assert_eq!(scan.violations.len(), 5, "{:?}", scan.violations);
    assert!(scan.violations[0].contains("sim (layer 6) uses report (layer 10)"));
    assert!(scan.violations[1].contains("analysis (layer 7) uses sweep (layer 11)"));
    assert!(scan.violations[2].contains("names std::"));
    assert!(scan.violations[3].contains("sim/grouped.rs:1: sim (layer 6) uses sweep (layer 11)"));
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
            .filter_map(|l| l.strip_prefix("pub mod "))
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
