"""The type stubs match the module: mypy's stubtest compares every class,
function, parameter name and default of asv_fixed_time.pyi with the
installed extension (a method added in Rust without its stub, or a
parameter renamed, fails here), and help() shows the paper's equations."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import asv_fixed_time as asv

HERE = pathlib.Path(__file__).resolve().parents[1]


def test_stubtest_finds_no_difference():
    done = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "asv_fixed_time",
         "--allowlist", str(HERE / "stubtest-allowlist.txt")],
        capture_output=True, text=True,
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_installed_stubs_are_the_committed_ones():
    installed = pathlib.Path(asv.__file__).with_name("__init__.pyi")
    assert installed.read_text() == (HERE / "asv_fixed_time.pyi").read_text()


def test_help_names_the_papers_equations():
    assert "(36)–(39)" in asv.FtuoIsmc.__doc__ and "inertia" in asv.FtuoIsmc.__doc__
    assert "eq. (24)" in asv.Ismc.__doc__
    assert "(29)–(31)" in asv.FtdoIsmc.__doc__
    assert "eqs. (10)–(12)" in asv.Vessel.__doc__
    assert asv.SampledController.step.__doc__
