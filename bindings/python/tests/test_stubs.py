"""The type stubs match the module: mypy's stubtest compares every class,
function, parameter name and default of python/asv_fixed_time/*.pyi with the
installed extension (a method added in Rust without its stub, or a
parameter renamed, fails here); every stub docstring is help()'s own
(sync_stub_docs.py --check); and help() shows the paper's equations."""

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


STUBS = HERE / "python" / "asv_fixed_time"


def test_the_installed_stubs_are_the_committed_ones():
    installed = pathlib.Path(asv.__file__).parent
    committed = sorted(p.name for p in STUBS.glob("*.pyi"))
    assert committed == sorted(p.name for p in installed.glob("*.pyi"))
    assert len(committed) == 5
    for name in committed:
        assert (installed / name).read_text() == (STUBS / name).read_text(), name


def test_the_stub_docstrings_are_help(tmp_path):
    sync = [sys.executable, str(HERE / "sync_stub_docs.py"), "--check"]
    done = subprocess.run(sync, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    # The check can fail: a docstring edited in a copy of the stubs.
    for p in STUBS.glob("*.pyi"):
        (tmp_path / p.name).write_text(p.read_text())
    laws = tmp_path / "_laws.pyi"
    text = laws.read_text()
    assert "The output map τ = h(t, x_c, y, y_d)" in text
    laws.write_text(text.replace("The output map τ = h(t, x_c, y, y_d)", "The output map", 1))
    done = subprocess.run(sync + ["--stubs", str(tmp_path)], capture_output=True, text=True)
    assert done.returncode == 1 and "_laws.pyi: 1 docstrings differ" in done.stdout
    # Every public class and its documented methods carry a docstring.
    import ast

    documented = 0
    for p in STUBS.glob("*.pyi"):
        for node in ast.walk(ast.parse(p.read_text())):
            if isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
                assert ast.get_docstring(node), f"{p.name}: {node.name} has no docstring"
                documented += sum(1 for f in node.body if isinstance(f, ast.FunctionDef) and ast.get_docstring(f))
    assert documented > 80
    # Static methods too: their docstrings, not staticmethod's own.
    model = (STUBS / "_model.pyi").read_text()
    assert "CyberShip II, the parameters of the paper's Table" in model
    assert "staticmethod(function)" not in "".join(p.read_text() for p in STUBS.glob("*.pyi"))


def test_every_name_of_the_extension_is_exported_and_stubbed():
    """__all__ is the extension's own, so a class added in Rust without a
    stub is a stubtest error, not a silent gap; and the stubs' __all__ names
    exactly those, each re-exported by __init__.pyi."""
    import ast

    assert asv.__all__ == list(asv.asv_fixed_time.__all__)
    tree = ast.parse((STUBS / "__init__.pyi").read_text())
    (listed,) = [ast.literal_eval(n.value) for n in tree.body
                 if isinstance(n, ast.Assign) and getattr(n.targets[0], "id", "") == "__all__"]
    assert sorted(listed) == sorted(asv.__all__)
    imported = {a.asname for n in tree.body if isinstance(n, ast.ImportFrom) for a in n.names}
    assert set(listed) - {"__version__"} <= imported


def test_help_names_the_papers_equations():
    assert "(36)–(39)" in asv.FtuoIsmc.__doc__ and "inertia" in asv.FtuoIsmc.__doc__
    assert "eq. (24)" in asv.Ismc.__doc__
    assert "(29)–(31)" in asv.FtdoIsmc.__doc__
    assert "eqs. (10)–(12)" in asv.Vessel.__doc__
    assert asv.SampledController.step.__doc__
