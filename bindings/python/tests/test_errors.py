"""Bad input raises a Python exception that names what is wrong; nothing panics.

Each message is checked for the field, its value and the rule, as the Rust
error states them (a binding that dropped the field, or turned every error
into a bare RuntimeError, fails here).
"""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import asv_fixed_time as asv


def paper_law():
    v = asv.Vessel.cybership2()
    return asv.FtuoIsmc(
        asv.InertiaModel.of(v),
        asv.FixedTimeGains.uniform(0.3, 5.0),
        asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.1, beta=2.0),
        asv.ObserverGains.section_5_3(),
    )


def desired():
    return asv.Desired.of_model(asv.Vessel.cybership2(), [1.0, 2.0, 0.5], [0.0, 0.0, 0.0],
                                [10.0, 0.0, 0.0])


def test_a_nan_gain_names_the_gain_and_its_value():
    with pytest.raises(asv.InvalidParameter, match=r"`xi_2` = NaN: must be finite") as e:
        asv.ReachingGains(xi_1=4.0, xi_2=math.nan, alpha=0.1, beta=2.0)
    assert isinstance(e.value, ValueError)
    assert e.value.field == "xi_2" and math.isnan(e.value.value)


def test_a_gain_outside_its_interval_names_the_interval():
    with pytest.raises(ValueError, match=r"`alpha` = 1\.5: must lie in the open interval \(0, 1\)"):
        asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=1.5, beta=2.0)
    with pytest.raises(ValueError, match=r"`rho` = 1: must lie in the open interval \(0, 1\)"):
        asv.FixedTimeGains.uniform(1.0, 5.0)


def test_a_per_axis_gain_names_its_axis():
    with pytest.raises(asv.InvalidParameter, match=r"`beta\[2\]` = -4: must be > 0"):
        asv.ObserverGains(lambda_1=[6.0] * 3, lambda_2=[6.0] * 3, beta=[9.0, 7.0, -4.0],
                          gamma=[0.3, 0.3, 0.6])


def test_a_negative_step_is_refused_and_the_state_is_kept():
    c = asv.SampledController(paper_law())
    c.step(0.02, [2.0, 1.0, 1.5], [0.0, 0.0, 0.0], desired())
    before = c.state.copy()
    with pytest.raises(asv.InvalidParameter, match=r"`dt` = -0\.02: must be > 0"):
        c.step(-0.02, [2.0, 1.0, 1.5], [0.0, 0.0, 0.0], desired())
    assert np.array_equal(c.state, before)
    with pytest.raises(asv.InvalidParameter, match=r"`max_substep` = 0: must be > 0"):
        asv.SampledController(paper_law(), max_substep=0.0)


def test_a_nan_measurement_names_its_axis():
    c = asv.SampledController(paper_law())
    with pytest.raises(asv.InvalidParameter, match=r"`nu\[1\]` = NaN: must be finite"):
        c.step(0.02, [2.0, 1.0, 1.5], [0.0, math.nan, 0.0], desired())


def test_a_wrong_shape_or_dtype_names_the_argument():
    v = asv.Vessel.cybership2()
    with pytest.raises(ValueError, match=r"nu: expected shape \(3,\) or \(n, 3\), got \(4,\)"):
        v.coriolis(np.zeros(4))
    with pytest.raises(ValueError, match=r"nu: expected shape \(3,\) or \(n, 3\), got \(3, 1\)"):
        v.coriolis(np.zeros((3, 1)))
    # Real numbers of any integer or floating dtype are taken (as NumPy
    # would cast them); bool, complex, strings and objects are refused.
    for bad, dtype in ((np.zeros(3, dtype=bool), "bool"), (np.zeros(3, dtype=complex), "complex128"),
                       ("abc", "<U3"), ([1.0, None, 2.0], "object")):
        with pytest.raises(TypeError, match=rf"tau: expected real numbers \(an integer or floating dtype\), got .* of dtype {dtype}"):
            v.plant_rhs(np.zeros(3), np.zeros(3), bad)
    with pytest.raises(ValueError, match=r"eta: expected shape \(3,\) or \(n, 3\), got \(2,\)"):
        v.plant_rhs([0.0, 0.0], [0.0] * 3, [0.0] * 3)
    with pytest.raises(ValueError, match=r"nu: a batch of 2 rows, but eta has 3"):
        v.plant_rhs(np.zeros((3, 3)), np.zeros((2, 3)), [0.0] * 3)
    with pytest.raises(ValueError, match=r"mass: expected shape \(3, 3\)"):
        asv.InertiaModel(np.eye(2))
    with pytest.raises(ValueError, match=r"state: expected shape \(9,\), got \(3,\)"):
        asv.SampledController(paper_law()).state = [0.0, 0.0, 0.0]


def test_an_unknown_or_missing_keyword_is_a_type_error_naming_it():
    with pytest.raises(TypeError, match=r"Vessel: `mass`: unknown field `mass`"):
        asv.Vessel(mass=20.0)
    with pytest.raises(TypeError, match=r"ReachingGains: missing field `beta`"):
        asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.1)


def test_the_ftuo_law_takes_only_an_inertia_model():
    v = asv.Vessel.cybership2()
    with pytest.raises(TypeError, match=r"knows only the inertia M"):
        asv.FtuoIsmc(v, asv.FixedTimeGains.uniform(0.3, 5.0),
                     asv.ReachingGains(xi_1=4.0, xi_2=4.0, alpha=0.1, beta=2.0),
                     asv.ObserverGains.section_5_3())
    with pytest.raises(asv.InvalidParameter, match=r"`mass\[1\]`"):
        asv.InertiaModel(np.array([[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]))


def test_an_unknown_preset_lists_the_presets():
    with pytest.raises(ValueError, match=r'no scenario preset named "ismc"; the presets are ismc-case1, '):
        asv.Scenario.preset("ismc")
    with pytest.raises(ValueError, match=r'no study preset named "model"; the presets are computational-delay, fixed-time, '):
        asv.Study.preset("model")


def test_a_malformed_scenario_file_names_the_key_and_line():
    text = asv.Scenario.preset("ismc-case1").to_toml()
    bad = text.replace("alpha = 0.5", "alpha = 5.0")
    assert bad != text
    with pytest.raises(asv.FileError, match=r"line \d+: invalid parameter `reaching.alpha` = 5") as e:
        asv.Scenario.from_toml(bad)
    line = text.splitlines()[e.value.line - 1]
    assert line.startswith("alpha")
    with pytest.raises(asv.FileError, match=r"unknown field `alfa`"):
        asv.Scenario.from_toml(text.replace("alpha = 0.5", "alfa = 0.5"))


def test_a_diverging_run_raises_with_its_time_and_state():
    text = asv.Scenario.preset("ismc-case1").to_toml()
    bad = text.replace("divergence_bound = 1000000.0", "divergence_bound = 1.5")
    assert bad != text
    with pytest.raises(asv.DivergenceError, match=r"run diverged at t = ") as e:
        asv.Scenario.from_toml(bad).run(horizon=1.0)
    assert isinstance(e.value, RuntimeError)
    assert e.value.state.shape == (21,)
    # The offending state is past the bound, and the time is where it was found.
    assert np.abs(e.value.state).max() > 1.5
    assert 0.0 <= e.value.time <= 1.0


def test_a_study_point_past_the_end_is_named():
    study = asv.Study.preset("model-error")
    with pytest.raises(IndexError, match=rf"index: {len(study)} is past the last of the study's 60 points"):
        study.run_point(len(study))
    with pytest.raises(TypeError, match=r"study: expected a Study or a preset name"):
        asv.run_sweep(3)


def test_rows_of_another_study_are_refused_by_name():
    steps = asv.Study.from_toml(
        'study = "step-size"\ncoarsest = 0.01\nlevels = 2\nhorizon = 0.5\nlaws = ["ismc-case1"]\n'
    )
    other = asv.Study.from_toml(
        'study = "model-error"\nseed = 1\nruns = 1\nhorizon = 0.5\nspread = 0.1\nlaws = ["ftuo-ismc"]\n'
    )
    row = other.run_point(0)
    with pytest.raises(ValueError, match=r"rows\[0\]: 2 inputs and 3 outputs, but study step-size has"):
        steps.rows_csv([row])
    broken = dict(steps.run_point(0).as_dict(), extra=[])
    with pytest.raises(ValueError, match=r"rows\[1\]"):
        steps.rows_csv([steps.run_point(0), asv.StudyRow.from_dict(broken)])


def test_a_per_axis_gain_of_the_wrong_length_names_its_key():
    with pytest.raises(TypeError, match=r"ObserverGains: `lambda_1`"):
        asv.ObserverGains(lambda_1=[6.0, 6.0], lambda_2=[6.0] * 3, beta=[9.0, 7.0, 4.0],
                          gamma=[0.3, 0.3, 0.6])
    with pytest.raises(TypeError, match=r"Vessel: `m`"):
        asv.Vessel(m="30")
    # NumPy arrays are accepted where a sequence is.
    g = asv.ObserverGains(lambda_1=np.full(3, 6.0), lambda_2=np.full(3, 6.0),
                          beta=np.array([9.0, 7.0, 4.0]), gamma=np.array([0.3, 0.3, 0.6]))
    assert g == asv.ObserverGains.section_5_3()


def test_study_rows_pickle_to_equal_rows():
    study = asv.Study.from_toml(
        'study = "model-error"\nseed = 1\nruns = 1\nhorizon = 1.0\nspread = 0.1\nlaws = ["ftuo-ismc"]\n'
    )
    row = study.run_point(0)
    back = pickle.loads(pickle.dumps(row))
    assert back == row and back.as_dict() == row.as_dict()
