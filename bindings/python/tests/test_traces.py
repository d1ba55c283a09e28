"""A scenario run from Python is the Rust run, to the last bit.

The Rust side is the command-line tool (`asv-fixed-time simulate`), a
separate process that shares only the library: its trace CSV holds every
10 ms record in shortest round-trip form, so float(text) is the exact value.
Catches: a column taken from the wrong field (eta_d for eta, s_dot for s),
a row offset, a scenario's settings lost on the way (step, horizon), a
record interval or an estimate column wrong.
"""

from __future__ import annotations

import csv
import pathlib

import numpy as np
import pytest

import asv_fixed_time as asv
from conftest import cargo

GROUPS = [
    ("eta", ["x", "y", "phi"]),
    ("nu", ["u", "v", "r"]),
    ("eta_d", ["x_d", "y_d", "phi_d"]),
    ("nu_d", ["u_d", "v_d", "r_d"]),
    ("s", ["s_1", "s_2", "s_3"]),
    ("tau", ["tau_1", "tau_2", "tau_3"]),
]


def rust_trace(repo: pathlib.Path, name: str, out: pathlib.Path) -> list[dict[str, str]]:
    cargo("run", "-q", "--bin", "asv-fixed-time", "--", "-q", "simulate",
          str(repo / "scenarios" / f"{name}.toml"), "--out", str(out))
    with open(out / "traces" / f"{name}.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("name", ["ismc-case1", "ftuo-ismc"])
def test_a_preset_run_from_python_equals_the_rust_run_bit_for_bit(repo, tmp_path, name):
    rows = rust_trace(repo, name, tmp_path)
    trace = asv.Scenario.load(repo / "scenarios" / f"{name}.toml").run()
    assert len(trace) == len(rows) == 5001
    assert np.array_equal(trace.t, np.array([float(r["t"]) for r in rows]))
    for attr, columns in GROUPS:
        ours = getattr(trace, attr)
        theirs = np.array([[float(r[c]) for c in columns] for r in rows])
        assert ours.shape == theirs.shape
        # Exact: the same library, the same operations, the same inputs.
        assert np.array_equal(ours, theirs), f"{name}: {attr} differs"
    # The columns the CSV does not hold, from the ones it does.
    assert np.array_equal(trace.eta_e, trace.eta - trace.eta_d)  # (20)
    rot = lambda phi: np.array([[np.cos(phi), -np.sin(phi), 0], [np.sin(phi), np.cos(phi), 0],  # noqa: E731
                                [0, 0, 1]])
    sigma_e = np.array([rot(e[2]) @ n - rot(ed[2]) @ nd for e, n, ed, nd in
                        zip(trace.eta, trace.nu, trace.eta_d, trace.nu_d)])
    np.testing.assert_allclose(trace.sigma_e, sigma_e, rtol=0, atol=1e-12)  # (15), (20)
    steps = round(trace.config()["horizon"] / trace.config()["step"])
    assert trace.step_tau.shape == (steps, 3)
    if name == "ftuo-ismc":
        est = np.array([[float(r[f"est_{i}"]) for i in (1, 2, 3)] for r in rows])
        true = np.array([[float(r[f"true_{i}"]) for i in (1, 2, 3)] for r in rows])
        assert np.array_equal(trace.estimate, est)
        assert np.array_equal(trace.estimated_truth, true)
    else:
        assert trace.estimate is None and trace.estimated_truth is None


def test_a_preset_and_its_scenario_file_are_the_same_run(repo):
    """Scenario.preset and Scenario.load of the committed file agree (the
    files are `asv-fixed-time presets`' output)."""
    a = asv.Scenario.preset("ismc-case2")
    b = asv.Scenario.load(repo / "scenarios" / "ismc-case2.toml")
    assert a.to_toml() == b.to_toml()
    assert asv.Scenario.from_toml(a.to_toml()).to_toml() == a.to_toml()


def test_run_overrides_reach_the_integrator():
    """horizon and step given to run() are the ones used: 1 s at h = 2 ms is
    101 records of 10 ms, and a run at h differs from one at h/2."""
    sc = asv.Scenario.preset("ismc-case1")
    coarse = sc.run(horizon=1.0, step=2e-3)
    fine = sc.run(horizon=1.0, step=1e-3)
    assert len(coarse) == 101 and coarse.t[-1] == pytest.approx(1.0)
    assert coarse.config()["step"] == 2e-3
    assert not np.array_equal(coarse.eta, fine.eta)
    # RK4 is fourth order: halving h moves the state by far less than h.
    assert np.abs(coarse.eta - fine.eta).max() < 1e-6


def test_metrics_are_the_reports_metrics(repo, tmp_path):
    """Trace.metrics() is what `simulate` writes to summary.json for the run,
    key by key (catches the observer's switching gains not reaching the
    Assumption 1 check, or a metric computed on another trace)."""
    import json

    cargo("run", "-q", "--bin", "asv-fixed-time", "--", "-q", "simulate",
          str(repo / "scenarios" / "ftdo-ismc.toml"), "--out", str(tmp_path))
    summary = json.loads((tmp_path / "summary.json").read_text())["runs"]["ftdo-ismc"]
    metrics = json.loads(json.dumps(asv.Scenario.preset("ftdo-ismc").run().metrics()))
    # summary.json adds the report's own keys about the run; every metric
    # is there, and only those are the report's.
    assert set(summary) - set(metrics) == {"law", "section", "bounds", "step_halving",
                                           "step_convergence", "warnings"}
    for key, value in metrics.items():
        assert value == summary[key], key
    assert metrics["assumption"]["beta"] == [9.0, 6.0, 3.0]
