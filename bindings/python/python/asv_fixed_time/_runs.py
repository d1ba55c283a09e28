"""The part of the extension whose stubs are _runs.pyi (a real module, so
that mypy.stubtest checks those stubs against it)."""

from .asv_fixed_time import (  # noqa: F401
    Trace,
    Scenario,
    StudyRow,
    Study,
    run_sweep,
    reaching_time_bound,
    observer_time_bound,
    lemma1_certificate,
)
