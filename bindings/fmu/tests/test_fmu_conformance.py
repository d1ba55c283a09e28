"""The FMU replays the conformance corpus (golden/conformance) through FMPy,
every case it can express, and must equal it bit for bit.

The FMU's law model and reference vessel are CyberShip II, it has no
actuator limits and no reset within a run, its uniform observer is the one
matching the paper's gains, and its own reference model runs the paper's
tau_d from the start time with max_step = max_substep. A case outside that
is skipped with its reason; the test below the replay checks that the
expressible cases still cover the three laws, both observers, the three
periods, a max_substep that does not divide the period and a start time
other than 0.

Each case is replayed as a Gauss-Seidel master drives it (set the inputs,
get the outputs, doStep) and, with one period of delay (the corpus's
`timing 1`, the FMU's default), also as a Jacobi master such as
libcosim drives it (set, doStep, get), once with own_reference = true where the FMU's own
reference model can produce the case's desired state, and once with
own_reference = false, eta_d, nu_d, tau_d set as inputs. At every sample
tau, s, eta_d_used and nu_d_used are compared with the corpus.
"""

from __future__ import annotations

import pathlib
import sys

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
FMU = REPO / "target" / "fmu" / "AsvFixedTimeController.fmu"
sys.path.insert(0, str(REPO / "bindings"))
import corpus  # noqa: E402
from fmu_support import DELAYED, FEEDTHROUGH, description, slave, unzipped, vec  # noqa: E402,F401  (fixtures too)

CASES = corpus.cases()
CYBERSHIP2 = [23.8, 1.76, 0.046, -2.0, -10.0, 0.0, 0.0, -1.0, -0.72253, -1.32742, -5.86643,
              -0.88965, -36.47287, -0.805, -7.25, -0.845, -3.45, 0.0313, 3.95645, 0.13, -1.9,
              0.08, -0.75]
PAPER_THRUST = [5.0, 2.0, 1.0, 0.1 * np.pi]


GAINS = (["rho", "k1", "k1_prime", "k1_double_prime", "k2", "k2_prime", "k2_double_prime"]
         + ["xi_1", "xi_2", "alpha", "beta"]
         + vec("lambda_1") + vec("lambda_2") + vec("observer_beta") + vec("gamma"))


def why_not(case: corpus.Case) -> str | None:
    """Why the FMU cannot express `case`, or None."""
    h = case.header
    if h["model"] != CYBERSHIP2 or h["reference_model"] != CYBERSHIP2:
        return "the FMU's vessel is CyberShip II"
    if case.limits is not None:
        return "the FMU has no actuator limits"
    if any(kind == "reset" for kind, _ in case.events):
        return "the FMU has no reset within a run"
    if case.observer == 1:
        p, u = h["paper_observer"], h["uniform_observer"]
        matching = p[0:3] + [2 * b for b in p[6:9]] + [1.0] * 6
        if p[0:3] != p[3:6] or u != matching:
            return "the FMU's uniform observer is the one matching the paper's gains"
    if any(s.dt != case.one("period") for s in case.samples()):
        return "the FMU's period is fixed"
    return None


def own_reference_fits(case: corpus.Case) -> bool:
    ref = case.header["reference"]
    return (case.header["reference_thrust"] == PAPER_THRUST and ref[0] == case.one("start")
            and ref[7] == case.one("max_substep"))


def replay(case, description, unzipped, own_reference, order):
    by_name = {v.name: v.valueReference for v in description.modelVariables}
    vr = lambda names: [by_name[n] for n in names]  # noqa: E731
    h = case.header
    # The same coding: 0 immediate (the FMU's feedthrough), 1 one period of delay.
    timing = int(case.one("timing"))
    assert (FEEDTHROUGH, DELAYED) == (0, 1)
    fmu = slave(description, unzipped, name=case.name, start=case.one("start"), timing=timing)
    fmu.enterInitializationMode()
    fmu.setReal(vr(["period", "max_substep"]), [case.one("period"), case.one("max_substep")])
    fmu.setReal(vr(GAINS), h["fixed_time"] + h["reaching"] + h["paper_observer"])
    fmu.setReal(vr(vec("eta_d0") + vec("nu_d0")), h["reference"][1:7])
    fmu.setInteger(vr(["law", "observer"]), [case.law, case.observer])
    fmu.setBoolean(vr(["own_reference"]), [own_reference])
    fmu.exitInitializationMode()
    inputs = vr(vec("eta") + vec("nu"))
    desired = vr(vec("eta_d") + vec("nu_d") + vec("tau_d"))
    outputs = vr(vec("tau") + vec("s") + vec("eta_d_used") + vec("nu_d_used"))
    t = case.one("start")
    samples = case.samples()

    def check(k, tau_of, sampled):
        """tau of sample `tau_of`; s and the desired state of sample `sampled`."""
        got = np.array(fmu.getReal(outputs))
        want_tau = samples[tau_of].tau if tau_of < len(samples) else None
        sample = samples[sampled]
        for name, at, want in (("tau", 0, want_tau), ("s", 3, sample.s), ("eta_d_used", 6, sample.eta_d),
                               ("nu_d_used", 9, sample.nu_d)):
            if want is not None:
                assert corpus.same_bits(got[at:at + 3], want), f"{order}, sample {k}: {name} {got[at:at + 3]} != {want}"

    for k, s in enumerate(samples):
        fmu.setReal(inputs, [*s.eta, *s.nu])
        if not own_reference:
            fmu.setReal(desired, [*s.eta_d, *s.nu_d, *s.tau_d])
        if order == "jacobi":
            # Set, step, get: after doStep(t_k) the tau for the next period
            # (sample k+1's, computed from sample k), s of sample k.
            if k == 0:
                check(k, 0, 0)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=s.dt)
            check(k, k + 1, k)
        else:
            # Set, get, step: tau applied from t_k; with one period of delay
            # s and the desired state are the last sample's.
            check(k, k, k - 1 if timing == DELAYED and k > 0 else k)
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=s.dt)
        t = s.time
    fmu.terminate()
    fmu.freeInstance()
    return len(case.samples())


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
@pytest.mark.parametrize("own_reference", [True, False], ids=["own-reference", "desired-inputs"])
@pytest.mark.parametrize("order", ["gauss-seidel", "jacobi"])
def test_the_fmu_replays_the_case_bit_for_bit(case, own_reference, order, description, unzipped):
    reason = why_not(case)
    if reason:
        pytest.skip(reason)
    if order == "jacobi" and case.one("timing") == 0:
        pytest.skip("direct feedthrough is for a Gauss-Seidel master (a Jacobi read is refused: "
                    "test_fmu_paths.py, test_libcosim.py)")
    if own_reference and not own_reference_fits(case):
        pytest.skip("the FMU's own reference model runs the paper's tau_d from the start time, "
                    "with max_step = max_substep")
    assert replay(case, description, unzipped, own_reference, order) == int(case.one("samples"))


def test_the_cases_the_fmu_expresses_cover_its_parameters():
    fit = [c for c in CASES if why_not(c) is None]
    assert {c.law for c in fit} == {0, 1, 2}
    assert {c.observer for c in fit if c.law != 0} == {0, 1}
    assert {c.one("period") for c in fit} >= {0.02, 0.05, 0.013}
    assert {c.one("max_substep") for c in fit} >= {1e-3, 3e-3}
    assert any(c.one("start") != 0 and own_reference_fits(c) for c in fit)
    assert any(c.header["fixed_time"][1] != c.header["fixed_time"][2] for c in fit)
    assert {c.one("timing") for c in fit} == {0, 1}
