//! The import scanner the layer tests (tests/architecture.rs) run: the
//! module paths a source file names (`crate::…`, `super::…` resolved, groups
//! over several lines, doc links), the re-exports of a folder's mod.rs, and
//! the cycles between a folder's files. Written here rather than with `syn`:
//! doc links and `super::` chains need the text, not only the syntax tree.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::architecture::{layer, CORE_LAYERS};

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
pub(crate) fn references(own: &[String], line: &str) -> Vec<Vec<String>> {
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
pub(crate) struct Scan {
    pub(crate) violations: Vec<String>,
    pub(crate) checked: usize,
    /// Per folder module, its files' imports of each other.
    pub(crate) siblings: BTreeMap<String, BTreeSet<(String, String)>>,
    /// Per folder module, the items its mod.rs re-exports and their file.
    pub(crate) reexports: BTreeMap<String, BTreeMap<String, String>>,
    /// Per folder module, the names of its files' modules: a file with
    /// `use super::*;` reaches a sibling by its bare name (`kinds::X`).
    pub(crate) children: BTreeMap<String, BTreeSet<String>>,
}

/// `pub use file::{A, B};` and `pub use file::A;` of a mod.rs: item → file.
pub(crate) fn reexports_of(text: &str) -> BTreeMap<String, String> {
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

pub(crate) fn scan_file(
    crate_name: &str,
    relative: &Path,
    text: &str,
    core: bool,
    scan: &mut Scan,
) {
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
pub(crate) fn cycles(edges: &BTreeSet<(String, String)>) -> Vec<String> {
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

pub(crate) fn scan_workspace() -> Scan {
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
