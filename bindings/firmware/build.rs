//! Puts memory.x where cortex-m-rt's link.x finds it, and turns the
//! conformance case the firmware replays (golden/conformance/
//! ftuo-paper-section-5-3.txt: FTUO-ISMC with the gains of Section 5.3,
//! the firmware's own law) into a table of its inputs, `$OUT_DIR/case.rs`.
//! The expected τ is not copied: `check_f64.py` reads it from the corpus.
use std::fmt::Write as _;

const CASE: &str = "../../golden/conformance/ftuo-paper-section-5-3.txt";

fn main() {
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").unwrap());
    std::fs::copy("memory.x", out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-changed={CASE}");

    let text = std::fs::read_to_string(CASE).unwrap_or_else(|e| panic!("{CASE}: {e}"));
    // The header must be the firmware's law: a case with other gains would
    // be replayed with the wrong ones.
    let expect = [
        ("law", "2"),
        ("observer", "0"),
        ("fixed_time", "0.3 5.0 5.0 5.0 5.0 5.0 5.0"),
        ("reaching", "4.0 4.0 0.1 2.0"),
        (
            "paper_observer",
            "6.0 6.0 6.0 6.0 6.0 6.0 9.0 7.0 4.0 0.3 0.3 0.6",
        ),
        ("max_substep", "0.001"),
        ("limits", "0"),
        ("start", "0.0"),
    ];
    for (key, value) in expect {
        let line = format!("{key} {value}");
        assert!(
            text.lines().any(|l| l == line),
            "{CASE}: expected the line `{line}`"
        );
    }
    let mut table = String::from(
        "/// The inputs of each sample of the replayed case: dt, η, ν, η_d, ν_d, τ_d, Θ_d.\n\
         // Data, not constants: π/2 and π/4 here are the corpus's measurements.\n\
         #[allow(clippy::approx_constant)]\n\
         pub const CASE: &[[f64; 19]] = &[\n",
    );
    let mut n = 0;
    for line in text.lines().filter(|l| l.starts_with("sample ")) {
        let x: Vec<f64> = line
            .split_whitespace()
            .skip(1)
            .map(|w| w.parse().unwrap())
            .collect();
        assert_eq!(x.len(), 36, "{CASE}: a sample line of {} numbers", x.len());
        table.push_str("    [");
        for v in &x[..19] {
            let _ = write!(table, "{v:?}, ");
        }
        table.push_str("],\n");
        n += 1;
    }
    assert!(n > 0, "{CASE}: no samples");
    table.push_str("];\n");
    std::fs::write(out.join("case.rs"), table).unwrap();
}
