"""Ground truth: eq. (1) on the whole design grid, and how close each optimiser came to it.

The grid is every C_a step times every L_a grid point (``length_resolution_mm``, or the file's
L_a step): 26 x 151 = 3926 designs for the paper. It shares the problem's evaluation cache with
the studies, and can be split over worker processes.
"""

from __future__ import annotations

import sys

import numpy as np
import pandas as pd

from gear_core.optimize.problem import EvaluationError, Problem
from gear_core.optimize.study import _context

WITHIN = 0.01   # "within 1 percent" of the grid's best


def _grid_points(problem: Problem):
    space = problem.space
    return [(int(ca), int(i)) for ca in space.ca_values() for i in space.la_indices()]


def _evaluate_points(problem: Problem, points, bar=None):
    failures = {}
    for ca, idx in points:
        try:
            problem.evaluate(ca, idx * problem.space.la_step)
        except EvaluationError as err:
            failures[(ca, idx)] = str(err)
        if bar is not None:
            bar.update(1)
    return failures


def _grid_worker(problem, points, out_q):
    failures = _evaluate_points(problem, points)
    out_q.put((problem.cache.new_entries(), failures))


def evaluate_grid(problem: Problem, *, workers: int = 1, show_progress: bool = False) -> pd.DataFrame:
    """Evaluate eq. (1) at every grid point; tidy table, one row per (point, condition)."""
    points = _grid_points(problem)
    todo = [p for p in points if p not in problem.cache]
    bar = None
    if show_progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(points), initial=len(points) - len(todo), desc="grid", unit="design",
                   file=sys.stderr, dynamic_ncols=True, leave=False)
    failures: dict = {}
    try:
        if workers <= 1 or len(todo) < 2 * workers:
            failures = _evaluate_points(problem, todo, bar)
        else:
            ctx = _context()
            out_q = ctx.Queue()
            chunks = [todo[k::workers] for k in range(workers)]
            procs = [ctx.Process(target=_grid_worker, args=(problem, c, out_q), daemon=True)
                     for c in chunks]
            for p in procs:
                p.start()
            for _ in procs:
                entries, fails = out_q.get()
                problem.cache.merge(entries)
                failures.update(fails)
                if bar is not None:
                    bar.update(len(entries) + len(fails))
            for p in procs:
                p.join()
    finally:
        if bar is not None:
            bar.close()

    space = problem.space
    rows = []
    for ca, idx in points:
        la = round(idx * space.la_step, 10)
        values = problem.cache._data.get((ca, idx))
        if values is None:
            for cond in problem.conditions:
                rows.append({"tip_relief_amount_um": ca, "tip_relief_length_mm": la, "la_index": idx,
                             "condition": cond, "objective": np.nan, "feasible": False,
                             "fail_reason": failures.get((ca, idx), "not evaluated"),
                             "pplte_um": np.nan, "pplte_ratio": np.nan})
            continue
        ev = problem.score(ca, la, values)
        for cond in problem.conditions:
            v = values[cond]
            rows.append({"tip_relief_amount_um": ca, "tip_relief_length_mm": la, "la_index": idx,
                         "condition": cond, "objective": ev.objective, "feasible": ev.feasible,
                         "fail_reason": "", "pplte_um": ev.pplte_um[cond],
                         "pplte_ratio": ev.pplte_um[cond] / problem.reference_um[cond],
                         **{k: v.get(k, np.nan) for k in
                            ("pplte_elastic_um", "max_contact_pressure_mpa", "effective_contact_ratio")}})
    return pd.DataFrame(rows)


def grid_best(grid: pd.DataFrame) -> pd.Series:
    """Row (first condition) of the best feasible grid point."""
    per = grid.drop_duplicates(["tip_relief_amount_um", "la_index"])
    per = per[per["feasible"] & per["objective"].notna()]
    if per.empty:
        raise ValueError("no feasible grid point")
    return per.loc[per["objective"].idxmin()]


def compare_with_grid(trials: dict[str, pd.DataFrame], grid: pd.DataFrame) -> pd.DataFrame:
    """One row per optimiser: its best against the grid's best.

    ``gap_percent`` = 100 (f_best - f_grid) / f_grid; ``trials_to_within_1_percent`` = number of
    trials (in trial order, 1-based) until the running best was within 1 percent of the grid's
    best (NaN if never).
    """
    g = grid_best(grid)
    rows = []
    for label, df in trials.items():
        per = df.drop_duplicates("trial").sort_values("trial")
        ok = per[(per["state"] == "COMPLETE") & per["feasible"]]
        row = {"optimiser": label, "n_trials": int(len(per)),
               "n_failed": int((per["state"] == "FAIL").sum()),
               "grid_objective": float(g["objective"]),
               "grid_tip_relief_amount_um": int(g["tip_relief_amount_um"]),
               "grid_tip_relief_length_mm": float(g["tip_relief_length_mm"])}
        if ok.empty:
            rows.append(row)
            continue
        b = ok.loc[ok["objective"].idxmin()]
        running = per["objective"].where((per["state"] == "COMPLETE") & per["feasible"]).cummin()
        hit = np.flatnonzero(running.to_numpy() <= g["objective"] * (1 + WITHIN))
        row.update({
            "best_objective": float(b["objective"]),
            "best_tip_relief_amount_um": int(b["tip_relief_amount_um"]),
            "best_tip_relief_length_mm": float(b["tip_relief_length_mm"]),
            "gap_percent": 100.0 * (float(b["objective"]) - float(g["objective"])) / float(g["objective"]),
            "amount_distance_um": abs(int(b["tip_relief_amount_um"]) - int(g["tip_relief_amount_um"])),
            "length_distance_mm": round(abs(float(b["tip_relief_length_mm"]) - float(g["tip_relief_length_mm"])), 10),
            "trials_to_within_1_percent": float(hit[0] + 1) if len(hit) else np.nan,
        })
        rows.append(row)
    return pd.DataFrame(rows)
