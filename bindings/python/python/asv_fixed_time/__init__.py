"""asv_fixed_time: Cui & Sun (2020), fixed-time trajectory tracking of an
autonomous surface vehicle, on NumPy arrays (the Rust crate asv-fixed-time,
through PyO3). Every class names the paper's equations in its docstring."""

from . import asv_fixed_time as _ext
from .asv_fixed_time import *  # noqa: F401,F403
from .asv_fixed_time import __version__  # noqa: F401

# The extension's own list (PyO3 adds every class and function to it), so
# a name added in Rust is in __all__ and stubtest sees it, stub or not.
__all__ = list(_ext.__all__)
