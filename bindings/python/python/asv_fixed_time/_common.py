"""The part of the extension whose stubs are _common.pyi (a real module, so
that mypy.stubtest checks those stubs against it)."""

from .asv_fixed_time import (  # noqa: F401
    InvalidParameter,
    DivergenceError,
    FileError,
)
