"""The model-error study on a Dask LocalCluster (2 worker processes) gives
the CLI's CSV byte for byte (`asv-fixed-time sweep --preset model-error`):
each point's row does not depend on which process ran it or in what order,
and the rows travel by pickle without losing a bit. Catches a row gathered
out of order, a point run with another point's inputs, a float rounded on
its way through pickling."""

from __future__ import annotations

import pickle

import asv_fixed_time as asv
import sweep_on_dask
from conftest import cargo


def test_the_model_error_study_on_dask_equals_the_cli_csv(tmp_path):
    cargo("run", "-q", "--bin", "asv-fixed-time", "--", "-q", "sweep", "--preset", "model-error",
          "--out", str(tmp_path))
    cli = (tmp_path / "model-error.csv").read_text()
    study = asv.Study.preset("model-error")
    ours = sweep_on_dask.sweep_on_dask(study, workers=2)
    assert ours.count("\n") == len(study) + 1 == 61
    assert ours == cli


def test_a_study_pickles_to_the_same_points():
    study = asv.Study.preset("model-error")
    back = pickle.loads(pickle.dumps(study))
    assert back.as_dict() == study.as_dict() and len(back) == len(study)
    row = back.run_point(3)
    assert row == study.run_point(3)
