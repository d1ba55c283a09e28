"""Shared helpers: the repository root and the Rust programs the tests compare with."""

from __future__ import annotations

import pathlib
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "bindings" / "python" / "examples"
sys.path.insert(0, str(EXAMPLES))


def cargo(*args: str, stdin: str | None = None) -> str:
    """Runs `cargo ARGS` at the repository root (the dev profile `cargo test`
    builds) and returns its stdout; a failure shows cargo's stderr."""
    done = subprocess.run(
        ["cargo", *args],
        cwd=REPO,
        input=stdin,
        capture_output=True,
        text=True,
    )
    if done.returncode != 0:
        pytest.fail(f"cargo {' '.join(args)} failed:\n{done.stderr[-4000:]}")
    return done.stdout


@pytest.fixture(scope="session")
def repo() -> pathlib.Path:
    return REPO
