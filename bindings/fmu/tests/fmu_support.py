"""What both FMU test files import: the built FMU, its model description
and unzipped folder (fixtures), value references by name, and an
instantiated slave. Not a conftest.py: bindings/python/tests has one, and
two modules named conftest clash when pytest runs both folders."""

from __future__ import annotations

import pathlib

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

REPO = pathlib.Path(__file__).resolve().parents[3]
FMU = REPO / "target" / "fmu" / "AsvFixedTimeController.fmu"
VESSEL_FMU = REPO / "target" / "fmu" / "AsvCyberShip2.fmu"
# The controller's `timing`, coded as the C ABI's ASV_TIMING_* and the corpus's
# `timing`: 0 direct feedthrough, 1 one period of delay (the default).
FEEDTHROUGH, DELAYED = 0, 1


@pytest.fixture(scope="module")
def description():
    assert FMU.exists(), "run python3 bindings/fmu/build_fmu.py first"
    return read_model_description(str(FMU))


@pytest.fixture(scope="module")
def unzipped():
    return extract(str(FMU))


def vrs(description, *names):
    by_name = {v.name: v.valueReference for v in description.modelVariables}
    return [by_name[n] for n in names]


def vec(name):
    return [f"{name}[{i}]" for i in (1, 2, 3)]


def slave(description, unzipped, name="controller", start=0.0, timing=None):
    """An instance after fmi2Instantiate and fmi2SetupExperiment(start),
    with the controller's `timing` set if given."""
    fmu = FMU2Slave(guid=description.guid, unzipDirectory=unzipped,
                    modelIdentifier=description.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=start)
    if timing is not None:
        fmu.setInteger(vrs(description, "timing"), [timing])
    return fmu
