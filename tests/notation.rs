//! `docs/notation.md` held to the code (issue 20): every Rust name its tables
//! list (first-column code spans; `a::b` paths and CamelCase names quoted
//! elsewhere) is looked up in the `.rs` files under `src/` and `crates/*/src/`.
//! Leading lower-case segments must be modules (`NAME.rs`, `NAME/`, `mod NAME`)
//! that define or `pub use` the next segment, which must be defined; each later
//! segment must be defined in a file defining or `impl`-ing the one before it.
//! This catches a stale row: an item renamed, removed or moved while the table
//! still lists it (the first run found `sim::rk4_step`, which lives in `ode`).

use std::fs;
use std::path::{Path, PathBuf};

/// Whether `c` may appear in a Rust identifier.
fn ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Byte offsets at which `word` occurs in `text` as a whole identifier.
fn word_at<'a>(text: &'a str, word: &'a str) -> impl Iterator<Item = usize> + 'a {
    text.match_indices(word).map(|(i, _)| i).filter(move |&i| {
        !text[..i].ends_with(ident_char) && !text[i + word.len()..].starts_with(ident_char)
    })
}

/// The lines of `text` that are not `//` comments, left-trimmed.
fn code_lines(text: &str) -> impl Iterator<Item = &str> {
    let lines = text.lines().map(str::trim_start);
    lines.filter(|t| !t.starts_with("//"))
}

/// Whether `text` has `name` as a whole identifier.
fn has_word(text: &str, name: &str) -> bool {
    word_at(text, name).next().is_some()
}

/// Whether `line` has `name` right after one of the space-separated
/// `keywords` (`fn name`, `mod name`, …).
fn after_keyword(line: &str, name: &str, keywords: &str) -> bool {
    word_at(line, name).any(|i| {
        let last = line[..i].trim_end().rsplit(|c: char| !ident_char(c)).next();
        last.is_some_and(|w| keywords.split(' ').any(|k| k == w))
    })
}

/// Whether `text` defines `name`: `fn`/`struct`/`enum`/`trait`/`type`/`const`/
/// `static`/`mod`/`union NAME`, a field `NAME:` opening a line, or (CamelCase
/// names only) an enum variant `NAME`, `NAME,`, `NAME(`, `NAME {` or `NAME =`
/// opening a line; leading `#[…]` attributes and `pub`/`pub(…)` are skipped.
fn defines(text: &str, name: &str) -> bool {
    let camel = name.starts_with(|c: char| c.is_ascii_uppercase());
    let items = "fn struct enum trait type const static mod union";
    code_lines(text).any(|line| {
        if after_keyword(line, name, items) {
            return true;
        }
        let mut t = line;
        while let Some(j) = t.strip_prefix("#[").and_then(|r| r.find(']')) {
            t = t[j + 3..].trim_start();
        }
        let vis = |i: usize| matches!(t[..i].trim_end(), "" | "pub" | "pub(crate)" | "pub(super)");
        let Some(i) = word_at(t, name).next().filter(|&i| vis(i)) else {
            return false;
        };
        let rest = t[i + name.len()..].trim_start();
        let assign = rest.starts_with('=') && !rest.starts_with("==") && !rest.starts_with("=>");
        (rest.starts_with(':') && !rest.starts_with("::"))
            || (camel && (rest.is_empty() || rest.starts_with([',', '(', '{']) || assign))
    })
}

/// Whether a module `name` exists: a file `NAME.rs`, a folder `NAME/` or a `mod NAME`.
fn is_module(sources: &[(String, String)], name: &str) -> bool {
    sources.iter().any(|(path, text)| {
        let mut parts = path.split('/');
        parts.any(|p| p == name || p.strip_suffix(".rs") == Some(name))
            || code_lines(text).any(|l| after_keyword(l, name, "mod"))
    })
}

/// Whether `text` has a `pub use` statement naming `name`.
fn reexports(text: &str, name: &str) -> bool {
    let mut uses = text.split("pub use ").skip(1).map(|u| u.split(';').next());
    uses.any(|u| has_word(u.unwrap_or_default(), name))
}

/// Whether `text` has an `impl` header (up to its `{`) naming `name`.
fn implements(text: &str, name: &str) -> bool {
    let mut impls = code_lines(text).filter(|t| t.starts_with("impl<") || t.starts_with("impl "));
    impls.any(|t| has_word(t.split('{').next().unwrap_or_default(), name))
}

/// Checks one path (`vessel::Vessel`, `Vessel::new`, `report::TRACE_HEADER`)
/// against `sources`; `Err` says which segment the code lacks.
fn check(path: &str, sources: &[(String, String)]) -> Result<(), String> {
    let segs: Vec<&str> = path.split("::").collect();
    let (last, upper) = (segs.len() - 1, |s: &&str| s.starts_with(char::is_uppercase));
    let mods = &segs[..segs.iter().position(upper).map_or(last, |i| i.min(last))];
    if let Some(m) = mods.iter().find(|m| !is_module(sources, m)) {
        return Err(format!("no module `{m}`"));
    }
    let head = segs[mods.len()];
    if !sources.iter().any(|(_, text)| defines(text, head)) {
        return Err(format!("`{head}` is not defined"));
    }
    let prefix = mods.join("/");
    let in_mods = |(p, t): &(String, String)| {
        let member = p.strip_prefix(prefix.as_str());
        member.is_some_and(|r| r == ".rs" || r.starts_with('/'))
            && (defines(t, head) || reexports(t, head))
    };
    if !mods.is_empty() && !sources.iter().any(in_mods) {
        return Err(format!("`{head}` is not in module `{}`", mods.join("::")));
    }
    let mut parent = head;
    for &seg in &segs[mods.len() + 1..] {
        let beside = |(_, t): &(String, String)| {
            (defines(t, parent) || implements(t, parent)) && defines(t, seg)
        };
        if !sources.iter().any(beside) {
            return Err(format!("`{seg}` is not defined beside `{parent}`"));
        }
        parent = seg;
    }
    Ok(())
}

/// The contents of the `` `…` `` code spans of `s` (an unclosed one runs to the end).
fn code_spans(s: &str) -> Vec<&str> {
    s.split('`').skip(1).step_by(2).collect()
}

/// The path of a code span that is a Rust name (`a::B`, maybe with generics
/// such as `Controller<T>` or a trailing `()`); `None` for anything else.
fn rust_path(span: &str) -> Option<&str> {
    let span = span.strip_suffix("()").unwrap_or(span);
    let (path, args) = span.split_once('<').unwrap_or((span, ">"));
    let args = args.strip_suffix('>')?;
    let ident = |g: &str| g.starts_with(|c: char| !c.is_ascii_digit()) && g.chars().all(ident_char);
    let generic = args.chars().all(|c| ident_char(c) || ", ".contains(c));
    (generic && path.split("::").all(ident)).then_some(path)
}

/// The names of a first cell: code spans joined by `, `, maybe followed by a
/// lower-case note such as ` (impl)`; a later bare name takes the first
/// name's prefix (`FixedTimeLaw::with_terms`, `terms`). `Err` for other forms.
fn first_cell_names(cell: &str) -> Result<Vec<String>, String> {
    let spans = code_spans(cell);
    let listed: Vec<String> = spans.iter().map(|s| format!("`{s}`")).collect();
    let rest = cell.strip_prefix(listed.join(", ").as_str()).unwrap_or("?");
    let note = rest.strip_prefix(" (").and_then(|r| r.strip_suffix(')'));
    let lower = |n: &str| n.chars().all(|c| c.is_ascii_lowercase() || c == ' ');
    if spans.is_empty() || !(rest.is_empty() || note.is_some_and(lower)) {
        return Err(format!("first cell is not a list of code names: {cell}"));
    }
    let (mut prefix, mut names) = ("", Vec::new());
    for (k, &span) in spans.iter().enumerate() {
        let path = rust_path(span).ok_or_else(|| format!("`{span}` is not a Rust name"))?;
        if k == 0 {
            prefix = path.rsplit_once("::").map_or("", |(p, _)| p);
        }
        let inherits = k > 0 && !prefix.is_empty() && !path.contains("::");
        let (pre, sep) = if inherits { (prefix, "::") } else { ("", "") };
        names.push(format!("{pre}{sep}{path}"));
    }
    Ok(names)
}

/// Checks every Rust name the tables of `notation` list against `sources`
/// (path below its `src/`, text): the number of names checked, and one line
/// per missing name or malformed first cell, with its notation.md line.
fn missing_names(notation: &str, sources: &[(String, String)]) -> (usize, Vec<String>) {
    let (mut checked, mut missing) = (0, Vec::new());
    for (n, line) in notation.lines().enumerate() {
        let row = line.replace("\\|", "\u{1}");
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let first = cells.get(1).copied().unwrap_or_default();
        if !line.starts_with('|') || first == "code" || first.chars().all(|c| "-: ".contains(c)) {
            continue;
        }
        let at = format!("notation.md:{}", n + 1);
        let names = first_cell_names(first).map_err(|e| missing.push(format!("{at}: {e}")));
        let Ok(mut names) = names else { continue };
        for cell in cells.iter().skip(2) {
            let quoted = code_spans(cell).into_iter().filter_map(rust_path);
            let typed = quoted.filter(|p| p.contains("::") || p.starts_with(char::is_uppercase));
            names.extend(typed.map(String::from));
        }
        for name in names {
            checked += 1;
            if let Err(why) = check(&name, sources) {
                missing.push(format!("{at}: `{name}`: {why}"));
            }
        }
    }
    (checked, missing)
}

/// The entries of `dir`; none if it is missing.
fn children(dir: &Path) -> Vec<PathBuf> {
    let entries = fs::read_dir(dir).into_iter().flatten();
    entries.flatten().map(|e| e.path()).collect()
}

/// Appends every `.rs` file below `dir` to `out` as (path below `base`, text).
fn walk(base: &Path, dir: &Path, out: &mut Vec<(String, String)>) {
    for path in children(dir) {
        if path.is_dir() {
            walk(base, &path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let text = fs::read_to_string(&path).expect("readable source");
            let rel = path.strip_prefix(base).expect("below its src/");
            out.push((rel.to_string_lossy().replace('\\', "/"), text));
        }
    }
}

/// Every `.rs` file below `src/` and `crates/*/src/` (either may be missing),
/// as (path relative to that `src/`, text).
fn sources() -> Vec<(String, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut bases = children(&root.join("crates"));
    bases.iter_mut().for_each(|c| c.push("src"));
    bases.push(root.join("src"));
    let mut out = Vec::new();
    bases.iter().for_each(|b| walk(b, b, &mut out));
    out
}

#[test]
fn every_name_in_notation_md_exists() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/notation.md");
    let notation = fs::read_to_string(path).expect("docs/notation.md is readable");
    let (checked, missing) = missing_names(&notation, &sources());
    assert!(missing.is_empty(), "stale rows:\n{}", missing.join("\n"));
    assert!(checked > 450, "only {checked} names checked: parser broken");
}

#[test]
fn a_planted_bogus_name_is_reported() {
    let notation = "| code | paper symbol | equation / section |\n\
                    |---|---|---|\n\
                    | `Vessel::new` | M, M⁻¹ | (10), validated |\n\
                    | `Vessel::no_such_method` | — | — |\n";
    let (checked, missing) = missing_names(notation, &sources());
    assert_eq!(checked, 2);
    let bogus = "notation.md:4: `Vessel::no_such_method`";
    let only_bogus = matches!(&missing[..], [m] if m.starts_with(bogus));
    assert!(only_bogus, "{missing:?}");
}
