"""A study's points on a Dask cluster: the model-error study (plants whose
inertia and damping are scaled by random factors while the laws keep the
nominal model), one closed-loop run per task, rows gathered in point order
and written as the CSV that ``asv-fixed-time sweep --preset model-error``
writes, byte for byte.

    python bindings/python/examples/sweep_on_dask.py [STUDY] [--scheduler ADDRESS] [--out FILE]

STUDY is a preset name or a study file (default: model-error). Without
--scheduler a LocalCluster of 2 worker processes runs it; with a scheduler
address (tcp://host:8786) the study's points go to that cluster, whose
workers need the same asv_fixed_time installed.
"""

from __future__ import annotations

import argparse
import os

import asv_fixed_time as asv


def run_point(study: asv.Study, index: int) -> asv.StudyRow:
    """One task: point `index` of `study` (the study and the row pickle)."""
    return study.run_point(index)


def load(name: str) -> asv.Study:
    return asv.Study.load(name) if os.path.exists(name) else asv.Study.preset(name)


def sweep_on_dask(study: asv.Study, scheduler: str | None = None, workers: int = 2) -> str:
    """Runs every point of `study` on the cluster; returns the CSV text."""
    from dask.distributed import Client, LocalCluster

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
    try:
        with Client(scheduler or cluster) as client:
            remote = client.scatter(study, broadcast=True)
            futures = client.map(run_point, [remote] * len(study), range(len(study)), pure=False)
            rows = client.gather(futures)
    finally:
        if cluster is not None:
            cluster.close()
    return study.rows_csv(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", nargs="?", default="model-error")
    parser.add_argument("--scheduler", default=None, help="address of a running Dask scheduler")
    parser.add_argument("--out", default=None, help="write the CSV here (default: stdout)")
    args = parser.parse_args()
    text = sweep_on_dask(load(args.study), args.scheduler)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    else:
        print(text, end="")


if __name__ == "__main__":
    main()
