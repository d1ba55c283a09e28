//! The committed outputs of `verification/` are those of its scripts, checked
//! by `cargo test` on a machine without Python: `verification/sources.json`
//! holds the SHA-256 of every script and output as `run.py` last wrote them;
//! a script edited without rerunning it, or an output edited by hand, fails
//! here. (What this cannot see — a different SymPy giving other output from
//! unchanged scripts — `python3 verification/run.py --check` in CI does.)

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use sha2::{Digest, Sha256};

#[derive(Deserialize)]
struct Sources {
    sources: BTreeMap<String, String>,
    outputs: BTreeMap<String, String>,
}

fn sha256_hex(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[test]
fn committed_verification_outputs_match_their_scripts() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("verification");
    let recorded: Sources =
        serde_json::from_str(&std::fs::read_to_string(dir.join("sources.json")).unwrap()).unwrap();
    // Every script and output of the directory is covered.
    for name in [
        "run.py",
        "derivations.py",
        "derivations_common.py",
        "derivations_model.py",
        "derivations_laws.py",
        "derivations_lyapunov.py",
        "derivations_lemma1.py",
        "derivations_conditions.py",
        "derivations_uniform.py",
        "derivations_uniform_lyapunov.py",
        "model.py",
        "vectors.py",
        "lemma1_settling.py",
    ] {
        assert!(recorded.sources.contains_key(name), "{name} not hashed");
    }
    for name in ["derivations.json", "vectors.json", "lemma1_settling.json"] {
        assert!(recorded.outputs.contains_key(name), "{name} not hashed");
    }
    let mut stale = Vec::new();
    for (name, hash) in recorded.sources.iter().chain(&recorded.outputs) {
        if &sha256_hex(&dir.join(name)) != hash {
            stale.push(name.clone());
        }
    }
    assert!(
        stale.is_empty(),
        "verification/{} changed since verification/run.py last ran: run \
         `python3 verification/run.py` (and `python3 verification/lemma1_settling.py` \
         if its inputs changed) and commit the result",
        stale.join(", verification/")
    );
}

#[test]
fn every_corrected_reading_holds_and_every_misprint_fails_as_printed() {
    // The derivation table the report embeds: the corrected form of every
    // record holds; a printed form, where the paper misprints it, fails.
    let records = asv_fixed_time::report::derivations().unwrap();
    assert_eq!(records.len(), 57);
    for r in &records {
        assert_eq!(r.corrected, "holds", "{}", r.id);
        if let Some(p) = &r.printed {
            assert_eq!(p, "fails", "{}: a printed form recorded as {p}", r.id);
        }
    }
    let misprints = records.iter().filter(|r| r.printed.is_some()).count();
    assert_eq!(misprints, 26);
}
