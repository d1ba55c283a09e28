#!/usr/bin/env python3
"""Regenerate verification/derivations.json and verification/vectors.json.

    python3 verification/run.py          # write both files and sources.json
    python3 verification/run.py --check  # regenerate in memory, exit 1 if the files are stale

sources.json records the SHA-256 of every script and of every committed output
(derivations.json, vectors.json, lemma1_settling.json), so that `cargo test`
(tests/verification.rs) fails when a script or an output was changed without
rerunning the scripts, on a machine without Python.
"""
import hashlib
import json
import os
import sys
import time

sys.dont_write_bytecode = True  # keep the tree clean
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import sympy  # noqa: E402
import mpmath  # noqa: E402
import numpy  # noqa: E402
import scipy  # noqa: E402

import derivations  # noqa: E402
import vectors  # noqa: E402

# numpy and scipy: the numerical search of the uniform-observer-condition record
PINNED = {"sympy": "1.14.0", "mpmath": "1.3.0", "numpy": "2.4.6", "scipy": "1.17.1"}


def dumps(obj):
    return json.dumps(obj, indent=1, sort_keys=True) + "\n"


SOURCES = ["run.py", "derivations.py", "derivations_common.py", "derivations_model.py", "derivations_laws.py",
           "derivations_lyapunov.py", "derivations_lemma1.py", "derivations_conditions.py",
           "derivations_uniform.py", "derivations_uniform_lyapunov.py", "model.py", "vectors.py",
           "lemma1_settling.py"]
OUTPUTS = ["derivations.json", "vectors.json", "lemma1_settling.json"]


def sha256_of(name, text=None):
    if text is None:
        with open(os.path.join(HERE, name), "rb") as fh:
            data = fh.read()
    else:
        data = text.encode("utf-8")
    return hashlib.sha256(data).hexdigest()


def sources_json(outputs):
    """The hashes of the scripts and outputs; `outputs` overrides files on disk."""
    return dumps({
        "sources": {n: sha256_of(n) for n in SOURCES},
        "outputs": {n: sha256_of(n, outputs.get(n)) for n in OUTPUTS},
        "note": "written by verification/run.py; checked by tests/verification.rs",
    })


def main(argv):
    check = "--check" in argv[1:]
    unknown = [a for a in argv[1:] if a != "--check"]
    if unknown:
        print(f"usage: {argv[0]} [--check]", file=sys.stderr)
        return 2
    for mod in (sympy, mpmath, numpy, scipy):
        ver = PINNED[mod.__name__]
        if mod.__version__ != ver:
            print(f"warning: {mod.__name__} {mod.__version__} installed, {ver} pinned "
                  "(output may differ)", file=sys.stderr)
    t0 = time.time()
    records = derivations.build()
    t1 = time.time()
    vecs = vectors.build()
    t2 = time.time()
    outputs = {"derivations.json": dumps(records), "vectors.json": dumps(vecs)}
    outputs["sources.json"] = sources_json(outputs)
    bad = [r["id"] for r in records if r["corrected"] != "holds"]
    summary = (f"{len(records)} derivation records ({t1 - t0:.1f} s), "
               f"{len(vecs['cases'])} vector cases ({t2 - t1:.1f} s)")
    if bad:
        print("note: corrected reading does not hold for: " + ", ".join(bad), file=sys.stderr)
    if check:
        stale = []
        for name, text in outputs.items():
            path = os.path.join(HERE, name)
            try:
                with open(path, encoding="utf-8") as fh:
                    current = fh.read()
            except FileNotFoundError:
                current = None
            if current != text:
                stale.append(name)
        if stale:
            print("STALE: verification/" + ", verification/".join(stale)
                  + " differ from what verification/run.py generates; run "
                  "`python3 verification/run.py` and commit the result", file=sys.stderr)
            return 1
        print("up to date: " + summary)
        return 0
    for name, text in outputs.items():
        with open(os.path.join(HERE, name), "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    print("wrote verification/derivations.json, vectors.json, sources.json: " + summary)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
