"""Grasp-placement tolerance study of the paper's task, planned on Dask distributed.

Each sample moves the two slaves' grasps on the plate (`master_grasp_from_grasp` of R2 and R3,
the paper's K_B* and K_C*) by a random offset, normal with standard deviation --sigma-mm per
axis, plans the task and records eps_p and each arm's sigma_min: one row per sample. The
samples come from one seeded generator and every plan is deterministic, so the table is the
same, bit for bit, however the samples are spread over workers (--check compares it with a
serial run).

    python examples/tolerance_study.py                         # a LocalCluster, one worker per core
    python examples/tolerance_study.py --scheduler tcp://host:8786 --samples 10000 --out study.csv
    python examples/tolerance_study.py --samples 40 --steps 100 --workers 2 --check

On a cluster, every worker needs the coop package (`pip install ./crates/python`) and the robot
file at the path --robots names (the repository's robots/ by default). docs/python.md says more.
"""

import argparse
import csv
import math
import re
import sys
from pathlib import Path

import numpy as np

import coop

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
SLAVES = ("R2", "R3")
# The slaves' grasps in tasks/paper-rx90l.toml, eq. (21): K_B* and K_C* (m).
GRASPS = {"R2": (-0.2, 1.8, 0.0), "R3": (0.2, 1.8, 0.0)}
COLUMNS = [
    "sample",
    *[f"{arm}_d{axis}_m" for arm in SLAVES for axis in "xyz"],
    "eps_p_max_m",
    "eps_p_final_m",
    "sigma_min_R1",
    "sigma_min_R2",
    "sigma_min_R3",
    "sigma_min",
    "within_limits",
    "error",
]


def offsets(samples: int, sigma_m: float, seed: int) -> np.ndarray:
    """The grasp offsets (m), shape (samples, 2, 3): one seeded generator for the whole study."""
    return np.random.default_rng(seed).normal(0.0, sigma_m, size=(samples, len(SLAVES), 3))


def task_text(offset: np.ndarray, robots: str) -> str:
    """The paper task's TOML with the slaves' grasps moved by `offset` (2 x 3, m)."""
    text = coop.PAPER_TASK_TOML.replace("../robots/", robots.rstrip("/") + "/")
    for arm, d in zip(SLAVES, offset):
        nominal = GRASPS[arm]
        old = "master_grasp_from_grasp = { xyz = [%s]" % ", ".join(map(str, nominal))
        # repr: the shortest text that reads back to the same float, so no sample is rounded.
        new = "master_grasp_from_grasp = { xyz = [%s]" % ", ".join(
            repr(float(x + dx)) for x, dx in zip(nominal, d)
        )
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    return text


def plan_samples(first: int, chunk: np.ndarray, steps: int, mode: str, robots: str) -> list:
    """The rows of samples first, first + 1, ...: what a Dask task computes."""
    rows = []
    for k, offset in enumerate(chunk):
        row = {"sample": first + k}
        for arm, d in zip(SLAVES, offset):
            row.update({f"{arm}_d{axis}_m": float(v) for axis, v in zip("xyz", d)})
        try:
            summary = coop.Task.from_toml(task_text(offset, robots)).plan(steps, mode).summary
        except coop.CoopError as error:
            nan = math.nan
            row.update({c: nan for c in COLUMNS[7:13]}, within_limits=False, error=str(error))
        else:
            sigma = summary["sigma_min"]
            row.update(
                eps_p_max_m=summary["eps_p_max_m"],
                eps_p_final_m=summary["eps_p_final_m"],
                sigma_min_R1=sigma[0],
                sigma_min_R2=sigma[1],
                sigma_min_R3=sigma[2],
                sigma_min=min(sigma),
                within_limits=summary["within_limits"],
                error="",
            )
        rows.append(row)
    return rows


def chunks(all_offsets: np.ndarray, size: int):
    for first in range(0, len(all_offsets), size):
        yield first, all_offsets[first : first + size]


def run_serial(all_offsets, steps, mode, robots, chunk):
    return [
        row
        for first, part in chunks(all_offsets, chunk)
        for row in plan_samples(first, part, steps, mode, robots)
    ]


def run_dask(all_offsets, steps, mode, robots, chunk, scheduler, workers):
    """The rows, planned on the scheduler at `scheduler`, or on a LocalCluster of `workers`
    processes (one thread each: a plan is single-threaded) when it is None."""
    from dask.distributed import Client, LocalCluster

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True)
        scheduler = cluster
    try:
        with Client(scheduler) as client:
            futures = [
                client.submit(plan_samples, first, part, steps, mode, robots, pure=False)
                for first, part in chunks(all_offsets, chunk)
            ]
            return [row for part in client.gather(futures) for row in part]
    finally:
        if cluster is not None:
            cluster.close()


def same_rows(a: list, b: list) -> bool:
    """Equal tables, floats bit for bit (NaN equal to NaN)."""
    if len(a) != len(b):
        return False
    for ra, rb in zip(a, b):
        for column in COLUMNS:
            x, y = ra[column], rb[column]
            if isinstance(x, float) and isinstance(y, float):
                if np.float64(x).tobytes() != np.float64(y).tobytes():
                    return False
            elif x != y:
                return False
    return True


def write_csv(rows: list, path: Path) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--samples", type=int, default=1000, help="number of perturbed grasps")
    parser.add_argument("--sigma-mm", type=float, default=2.0, help="offset std per axis (mm)")
    parser.add_argument("--seed", type=int, default=24, help="seed of the offsets")
    parser.add_argument("--steps", type=int, default=400, help="N of each plan")
    parser.add_argument("--mode", default="newton", help="planner mode")
    parser.add_argument("--chunk", type=int, default=25, help="samples per Dask task")
    parser.add_argument("--scheduler", help="a Dask scheduler's address (default: a LocalCluster)")
    parser.add_argument("--workers", type=int, default=None, help="LocalCluster worker processes")
    parser.add_argument("--robots", default=str(ROBOTS), help="directory of rx90l.toml on workers")
    parser.add_argument("--serial", action="store_true", help="plan in this process, no Dask")
    parser.add_argument("--check", action="store_true", help="also plan serially and compare")
    parser.add_argument("--out", type=Path, help="write the table as CSV here")
    args = parser.parse_args(argv)

    all_offsets = offsets(args.samples, args.sigma_mm * 1e-3, args.seed)
    common = (all_offsets, args.steps, args.mode, args.robots, args.chunk)
    if args.serial:
        rows = run_serial(*common)
    else:
        rows = run_dask(*common, args.scheduler, args.workers)
    if args.check:
        if not same_rows(rows, run_serial(*common)):
            print("the distributed table differs from the serial one", file=sys.stderr)
            return 1
        print(f"{len(rows)} samples: the distributed table equals the serial one, bit for bit")
    if args.out:
        write_csv(rows, args.out)
    planned = [r for r in rows if not r["error"]]
    if planned:
        eps = max(r["eps_p_max_m"] for r in planned)
        sigma = min(r["sigma_min"] for r in planned)
        within = sum(bool(r["within_limits"]) for r in planned)
        print(
            f"{len(planned)} of {len(rows)} planned ({args.mode}, N = {args.steps}, "
            f"sigma = {args.sigma_mm} mm): max eps_p {eps:.3e} m, smallest sigma_min {sigma:.4f}, "
            f"{within} within every joint limit"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
