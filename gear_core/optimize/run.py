"""One call for the CLI and the pipeline: studies, Pareto front, optimum, optional grid."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import pandas as pd

from gear_core.config import Design, Experiment
from gear_core.optimize.problem import EvaluationCache, Evaluator, OptimizationError, Problem
from gear_core.optimize.study import (best_trial, design_toml, pareto_table, run_study,
                                      study_name, trials_table)


@dataclass
class OptimizationResult:
    problem: Problem
    sampler: str
    study_name: str
    trials: pd.DataFrame                    # single-objective study, tidy
    pareto: pd.DataFrame                    # multi-objective Pareto front, tidy (may be empty)
    multi_trials: pd.DataFrame              # multi-objective study, tidy (may be empty)
    optimum: Design
    best: dict                              # CLI "best" keys
    grid: pd.DataFrame | None = None
    comparison: pd.DataFrame | None = None
    elapsed_s: dict = field(default_factory=dict)

    @property
    def n_trials(self) -> int:
        return int(self.trials["trial"].nunique()) if not self.trials.empty else 0

    @property
    def pareto_size(self) -> int:
        return int(self.pareto["trial"].nunique()) if not self.pareto.empty else 0

    def toml(self, name: str = "optimum") -> str:
        return design_toml(self.optimum, name)

    def summary(self) -> dict:
        """JSON keys of DESIGN.md section 5 (and a few more)."""
        p = self.problem
        out = {
            "best": self.best,
            "n_trials": self.n_trials,
            "n_failed": int((self.trials.drop_duplicates("trial")["state"] == "FAIL").sum())
            if not self.trials.empty else 0,
            "pareto_size": self.pareto_size,
            "study": self.study_name,
            "sampler": self.sampler,
            "evaluator": p.evaluator_name,
            "pplte": p.pplte,
            "base": {"design": p.base_name, "objective": p.base_objective,
                     "pplte_um": dict(p.reference_um)},
            "improvement_percent": {c: 100.0 * (1 - self.best["pplte_um"][c] / p.reference_um[c])
                                    for c in p.conditions},
            "evaluations": len(p.cache),
            "elapsed_s": self.elapsed_s,
            "optimum_toml": self.toml(),
        }
        if self.comparison is not None:
            out["grid"] = {r["optimiser"]: {k: (None if pd.isna(v) else v) for k, v in r.items()
                                            if k != "optimiser"}
                           for r in self.comparison.to_dict("records")}
        return out


def _best_info(problem: Problem, trial) -> dict:
    ca = int(trial.params["tip_relief_amount_um"])
    la = float(trial.user_attrs["tip_relief_length_mm"])
    values = trial.user_attrs["values"]
    col = problem.pplte_column
    return {
        "tip_relief_amount_um": ca, "tip_relief_length_mm": la,
        "objective": float(trial.user_attrs["objective"]), "trial": trial.number,
        "pplte_um": {c: values[c][col] for c in problem.conditions},
        "max_contact_pressure_mpa": {c: values[c].get("max_contact_pressure_mpa")
                                     for c in problem.conditions},
        "apply_to": list(problem.space.apply_to), "kind": problem.space.kind,
    }


def optimize_experiment(exp: Experiment, *, evaluator: Evaluator | None = None, trials: int | None = None,
                        seed: int | None = None, storage: str | None = None, workers: int = 1,
                        sampler: str = "nsga2", multi: bool = True, multi_trials: int | None = None,
                        grid: bool = False, compare_tpe: bool = False, show_progress: bool = False,
                        cache: EvaluationCache | None = None, store_root=None,
                        problem: Problem | None = None) -> OptimizationResult:
    """Run the weighted-sum study (paper eq. 1), the NSGA-II multi-objective study and, with
    ``grid=True``, the exhaustive grid and the comparison of the optimisers with it."""
    problem = problem or Problem.from_experiment(exp, evaluator, cache=cache)
    n = int(trials if trials is not None else exp.optimization.trials)
    s = int(seed if seed is not None else exp.optimization.seed)
    kw = dict(seed=s, storage=storage, workers=workers, show_progress=show_progress,
              store_root=store_root)
    elapsed = {}
    t0 = time.perf_counter()
    study = run_study(problem, mode="single", sampler=sampler, n_trials=n, **kw)
    elapsed["single"] = time.perf_counter() - t0
    table = trials_table(study, problem, sampler=sampler, mode="single")
    bt = best_trial(study)
    if bt is None:
        reasons = table["fail_reason"].replace("", pd.NA).dropna().unique()[:3] if not table.empty else []
        raise OptimizationError(
            f"{problem.source}: no feasible trial in {n} trials"
            + (f" (failures: {'; '.join(reasons)})" if len(reasons) else
               " (the constraints max_contact_pressure_mpa / min_contact_ratio may be too strict)"))
    best = _best_info(problem, bt)
    optimum = problem.design(best["tip_relief_amount_um"], best["tip_relief_length_mm"])

    pareto = multi_table = pd.DataFrame()
    if multi:
        t0 = time.perf_counter()
        mstudy = run_study(problem, mode="multi", sampler="nsga2",
                           n_trials=int(multi_trials or n), **kw)
        elapsed["multi"] = time.perf_counter() - t0
        multi_table = trials_table(mstudy, problem, sampler="nsga2", mode="multi")
        pareto = pareto_table(mstudy, problem)

    grid_df = comparison = None
    tables = {f"{sampler} (eq. 1)": table}
    if compare_tpe:
        other = "tpe" if sampler == "nsga2" else "nsga2"
        t0 = time.perf_counter()
        ostudy = run_study(problem, mode="single", sampler=other, n_trials=n, **kw)
        elapsed[f"single_{other}"] = time.perf_counter() - t0
        tables[f"{other} (eq. 1)"] = trials_table(ostudy, problem, sampler=other, mode="single")
    if grid:
        from gear_core.optimize.grid import compare_with_grid, evaluate_grid

        t0 = time.perf_counter()
        grid_df = evaluate_grid(problem, workers=workers, show_progress=show_progress)
        elapsed["grid"] = time.perf_counter() - t0
        comparison = compare_with_grid(tables, grid_df)
    problem.cache.save()
    return OptimizationResult(problem, sampler, study_name(problem, "single", sampler, s), table,
                              pareto, multi_table, optimum, best, grid_df, comparison, elapsed)


def optimum_table(design: Design, name: str = "optimum") -> pd.DataFrame:
    """A design as a tidy table, one row per member (``design``, ``member``, tip-relief kind,
    amount, length, crowning); ``design_from_table`` reads it back."""
    rows = []
    for member in ("pinion", "gear"):
        mod = getattr(design, member)
        r = mod.tip_relief
        rows.append({"design": name, "member": member,
                     "tip_relief_kind": r.kind if r else "",
                     "tip_relief_amount_um": r.amount_um if r else 0.0,
                     "tip_relief_length_mm": r.length_mm if r and r.length_mm is not None else float("nan"),
                     "crowning_um": mod.crowning_um})
    return pd.DataFrame(rows)


def design_from_table(df: pd.DataFrame, name: str = "optimum") -> Design:
    """Inverse of :func:`optimum_table`."""
    from gear_core.config import FlankModification, TipRelief

    parts = {}
    rows = df[df["design"] == name]
    if rows.empty:
        raise OptimizationError(f"no design {name!r} in the table")
    for r in rows.to_dict("records"):
        relief = None
        if r["tip_relief_kind"]:
            relief = TipRelief(kind=r["tip_relief_kind"], amount_um=float(r["tip_relief_amount_um"]),
                               length_mm=float(r["tip_relief_length_mm"]))
        parts[r["member"]] = FlankModification(tip_relief=relief, crowning_um=float(r["crowning_um"]))
    return Design(**parts)


def with_optimum(exp: Experiment, table: pd.DataFrame, name: str = "optimum") -> Experiment:
    """The experiment with the optimised design added to ``designs`` (for the later stages)."""
    return exp.model_copy(update={"designs": {**exp.designs, name: design_from_table(table, name)}})
