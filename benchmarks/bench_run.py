"""Benchmark: the instance queries of ``make run``'s driver (pipelines.run.Runner) and of the store
IO manager, on the two small experiments of the pipeline tests (tests/pipeline_chain.py).

Ours: the Runner asks the instance once per pass of its status for each asset's latest
materialisation, the IO manager once per step for each dependency's recorded version. Baseline,
side by side in the same process on the same store and instance: the same code asking again
for every asset that reads it (a Runner whose ``latest`` does not keep the answer, an IO manager
whose per-step memory is switched off). Timed: a ``make run`` with nothing to do (every stage's
status of both experiments) and the re-materialisation of one multi-asset step (the LTCA of the
paper's designs: four outputs, six dependencies). CPU seconds, medians of repeats; prints ONE
JSON line.

    .venv/bin/python benchmarks/bench_run.py [--repeats 3]
"""
import argparse
import contextlib
import json
import os
import platform
import statistics
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

import dagster as dg  # noqa: E402

from pipeline_chain import RUN_CONFIG, make_chain  # noqa: E402
from pipelines import io_manager, run  # noqa: E402

LTCA = {dg.AssetKey(k) for k in ("ltca", "ltca_lte", "ltca_pair_load", "ltca_load_distribution")}


class AskingRunner(run.Runner):
    """The baseline driver: asks the instance each time an asset's materialisation is read."""

    def latest(self, key, partition):
        return run.latest_materialization(self.instance, key, partition)


class NoMemory(dict):
    """The baseline IO manager's per-step memory: forgets every answer."""

    def setdefault(self, key, default=None):
        return {}


def counted(module, name, counter):
    real = getattr(module, name)

    def wrapper(*args, **kwargs):
        counter[0] += 1
        return real(*args, **kwargs)

    setattr(module, name, wrapper)
    return real


def timed(chain, runner_class, deps_memory):
    """(CPU s of a make run with nothing to do, CPU s of the LTCA step, instance queries of each)."""
    queries = [0]
    real_run = counted(run, "latest_materialization", queries)
    real_io = counted(io_manager, "recorded_version", queries)
    io_manager._DEPS = deps_memory
    try:
        with chain.instance() as instance:
            runner = runner_class(chain.defs(), instance, run_config=RUN_CONFIG)
            t0 = time.process_time()
            runner.run(["paper", "variant"])
            idle = time.process_time() - t0
            assert not runner.done, runner.done               # up to date: nothing recomputed
            idle_queries, queries[0] = queries[0], 0
            t0 = time.process_time()
            assert runner.execute(LTCA, "paper")
            step = time.process_time() - t0
    finally:
        run.latest_materialization, io_manager.recorded_version = real_run, real_io
    return idle, step, idle_queries, queries[0]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    os.environ.setdefault("GEARCORE_STORE", tempfile.mkdtemp())
    with tempfile.TemporaryDirectory() as tmp, contextlib.redirect_stdout(sys.stderr):   # the driver's log
        chain = make_chain(Path(tmp) / "chain")
        ours, base = [], []
        for _ in range(args.repeats):
            ours.append(timed(chain, run.Runner, {}))
            base.append(timed(chain, AskingRunner, NoMemory()))
    med = {name: [statistics.median(r[i] for r in rows) for i in range(4)] for name, rows in (("ours", ours),
                                                                                              ("baseline", base))}
    out = {"bench": "make_run_instance_queries",
           "idle_run_cpu_s": med["ours"][0], "baseline_idle_run_cpu_s": med["baseline"][0],
           "idle_ratio": med["baseline"][0] / med["ours"][0],
           "idle_queries": med["ours"][2], "baseline_idle_queries": med["baseline"][2],
           "ltca_step_cpu_s": med["ours"][1], "baseline_ltca_step_cpu_s": med["baseline"][1],
           "ltca_step_queries": med["ours"][3], "baseline_ltca_step_queries": med["baseline"][3],
           "machine": platform.machine(), "cpus": os.cpu_count(),
           "date": datetime.now(timezone.utc).date().isoformat()}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
