"""The conformance corpus (golden/conformance/*.txt), read for the Python-side
tests of the bindings (the Python package's and the FMU's).

Each case is a configuration of the sampled controller and a sequence of
events: a `reset` (the controller's clock restarts at t, its state is
forgotten) or a `sample` (what the Rust SampledController was given and what
it returned). The format is written out in docs/conformance.md; this reader
knows it from there, not from the generator's code.
"""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np

CORPUS = pathlib.Path(__file__).resolve().parents[1] / "golden" / "conformance"

# VesselParams in declaration order, the order of the `model` and
# `reference_model` lines (docs/conformance.md).
VESSEL_FIELDS = (
    "m", "i_z", "x_g", "x_u_dot", "y_v_dot", "y_r_dot", "n_v_dot", "n_r_dot",
    "x_u", "x_abs_u_u", "x_uuu", "y_v", "y_abs_v_v", "y_abs_r_v", "y_r",
    "y_abs_v_r", "y_abs_r_r", "n_v", "n_abs_v_v", "n_abs_r_v", "n_r",
    "n_abs_v_r", "n_abs_r_r",
)

# The header's keywords and how many numbers each carries.
HEADER = {
    "law": 1, "observer": 1, "fixed_time": 7, "reaching": 4, "paper_observer": 12,
    "uniform_observer": 12, "max_substep": 1, "model": 23, "limits": 1, "magnitude": 3,
    "rate": 3, "anti_windup": 1, "reference_model": 23, "reference_thrust": 4,
    "reference": 8, "start": 1, "period": 1, "timing": 1, "samples": 1,
}

# A sample line's numbers, in order, with their lengths.
SAMPLE = (
    ("dt", 1), ("eta", 3), ("nu", 3), ("eta_d", 3), ("nu_d", 3), ("tau_d", 3),
    ("theta_d", 3), ("s", 3), ("tau", 3), ("limited", 1), ("state", 9), ("time", 1),
)


@dataclasses.dataclass
class Sample:
    """One `sample` line: inputs (dt, eta, nu and the desired state) and the
    Rust results (s before the step, tau, limited, the state and clock after)."""

    dt: float
    eta: np.ndarray
    nu: np.ndarray
    eta_d: np.ndarray
    nu_d: np.ndarray
    tau_d: np.ndarray
    theta_d: np.ndarray
    s: np.ndarray
    tau: np.ndarray
    limited: bool
    state: np.ndarray
    time: float


@dataclasses.dataclass
class Case:
    """One case: its name, its header's numbers by keyword, its events."""

    name: str
    header: dict[str, list[float]]
    events: list  # of ("reset", t) or ("sample", Sample)

    def one(self, key: str) -> float:
        (value,) = self.header[key]
        return value

    @property
    def law(self) -> int:
        return int(self.one("law"))

    @property
    def observer(self) -> int:
        return int(self.one("observer"))

    def vessel_params(self, key: str = "model") -> dict[str, float]:
        return dict(zip(VESSEL_FIELDS, self.header[key]))

    @property
    def limits(self) -> dict | None:
        if not self.one("limits"):
            return None
        return {"magnitude": self.header["magnitude"], "rate": self.header["rate"],
                "anti_windup": bool(self.one("anti_windup"))}

    def samples(self) -> list[Sample]:
        return [e[1] for e in self.events if e[0] == "sample"]


class CorpusError(ValueError):
    """A malformed corpus file: the message names the file and line."""


def parse(path: pathlib.Path) -> Case:
    name, header, events = None, {}, []

    def need(ok: bool, where: str, what: str) -> None:
        if not ok:
            raise CorpusError(f"{where}: {what}")

    for number, text in enumerate(path.read_text().splitlines(), start=1):
        words = text.split()
        if not words or words[0].startswith("#"):
            continue
        key, rest = words[0], words[1:]
        where = f"{path.name}:{number}"
        if key == "case":
            need(len(rest) == 1 and name is None, where, "one `case` line with one name")
            name = rest[0]
            continue
        try:
            values = [float(w) for w in rest]
        except ValueError as e:
            raise CorpusError(f"{where}: {e}") from None
        if key in HEADER:
            need(not events, where, f"{key} after the first event")
            need(key not in header, where, f"{key} given twice")
            need(len(values) == HEADER[key], where, f"{key} needs {HEADER[key]} numbers")
            header[key] = values
        elif key == "reset":
            need(len(values) == 1, where, "reset needs 1 number")
            events.append(("reset", values[0]))
        elif key == "sample":
            want = sum(n for _, n in SAMPLE)
            need(len(values) == want, where, f"sample needs {want} numbers, has {len(values)}")
            fields, at = {}, 0
            for field, n in SAMPLE:
                chunk = values[at:at + n]
                fields[field] = chunk[0] if n == 1 else np.array(chunk)
                at += n
            need(fields["limited"] in (0.0, 1.0), where, "limited must be 0 or 1")
            fields["limited"] = bool(fields["limited"])
            events.append(("sample", Sample(**fields)))
        else:
            raise CorpusError(f"{where}: unknown keyword {key!r}")
    need(name == path.stem, path.name, f"case {name!r} is not its file's name")
    need(set(header) == set(HEADER), path.name, f"missing {sorted(set(HEADER) - set(header))}")
    case = Case(name, header, events)
    need(0 < len(case.samples()) == int(case.one("samples")), path.name, "the sample count")
    return case


def same_bits(a, b) -> bool:
    """Equal as IEEE doubles bit for bit (-0.0 and 0.0 differ; np.array_equal
    would not tell them apart)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


def cases() -> list[Case]:
    found = sorted(CORPUS.glob("*.txt"))
    if not found:
        raise CorpusError(f"no corpus in {CORPUS}: cargo run --example conformance_corpus")
    return [parse(p) for p in found]
