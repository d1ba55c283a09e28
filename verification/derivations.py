"""Symbolic checks of Cui & Sun (2020) against docs/errata.md.  Builds derivations.json records.

The checks are split by part of the paper; build() runs them in this order:

- derivations_model.py: the vessel model (8)-(12), (15)-(21), (35)-(36)
- derivations_laws.py: the closed loops (24)-(25), (28), (31)-(32), (39)-(40) and the observer
  error systems (29)-(30), (37)-(38)
- derivations_lyapunov.py: (26)-(27), (33)-(34), (41), Lemma 2 (5), T_0, T_2, the least upper
  bound of the reaching time of (25)
- derivations_lemma1.py: Lemma 1, (2), (3), (23), (28)
- derivations_conditions.py: Assumption 1, the observer and gain conditions of Section 5, the
  citations
- derivations_uniform.py, derivations_uniform_lyapunov.py: beyond the paper, the uniform observer

derivations_common.py holds the symbols, verdict() and record() they share.  Every verdict is
computed: "holds" means SymPy reduced (lhs − rhs) to 0; "fails" means a substitution
(recorded in "detail") makes lhs − rhs non-zero (evaluated to 30 digits).
"""
from derivations_common import RECORDS
from derivations_conditions import check_citations, check_observer_conditions
from derivations_laws import check_observers, check_reaching_laws
from derivations_lemma1 import check_lemma1
from derivations_lyapunov import check_lemma2, check_lyapunov, check_sharp_reaching_time
from derivations_model import check_coriolis, check_damping, check_mass, check_rotation, check_transformed
from derivations_uniform import check_uniform_homogeneity, check_uniform_observer
from derivations_uniform_lyapunov import check_uniform_condition, check_uniform_finite_time


def build():
    RECORDS.clear()
    check_rotation()
    check_mass()
    check_coriolis()
    check_damping()
    check_transformed()
    check_reaching_laws()
    check_observers()
    check_lyapunov()
    check_lemma2()
    check_sharp_reaching_time()
    check_lemma1()
    check_observer_conditions()
    check_citations()
    check_uniform_observer()
    check_uniform_condition()
    check_uniform_finite_time()
    check_uniform_homogeneity()
    ids = [r_["id"] for r_ in RECORDS]
    assert len(ids) == len(set(ids)), "duplicate ids"
    return list(RECORDS)
