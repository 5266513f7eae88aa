"""Tip-relief optimisation (paper section 3) with Optuna.

Quick use::

    from gear_core.config import load_experiment
    from gear_core import optimize

    exp = load_experiment("experiments/paper_2022/gear_set.toml")
    res = optimize.optimize_experiment(exp, grid=True)      # evaluator: gear_core.ltca
    res.optimum            # Design "optimum"
    print(res.toml())      # [designs.optimum] snippet
    res.trials, res.pareto, res.grid, res.comparison        # tidy DataFrames

Lower level: :class:`Problem` (search space, eq. (1), constraints, evaluation cache),
:func:`run_study` (Optuna study on a storage, resumable, N worker processes),
:func:`trials_table`, :func:`pareto_table`, :func:`evaluate_grid`, :func:`compare_with_grid`,
figures in :mod:`gear_core.optimize.figures`.
"""

from gear_core.optimize.analytic import AnalyticEvaluator
from gear_core.optimize.grid import compare_with_grid, evaluate_grid, grid_best
from gear_core.optimize.problem import (EvaluationCache, EvaluationError, Evaluator, LTCAEvaluator,
                                        OptimizationError,
                                        Problem, SearchSpace, evaluator_for_experiment)
from gear_core.optimize.run import (OptimizationResult, design_from_table, optimize_experiment,
                                    optimum_table, with_optimum)
from gear_core.optimize.study import (best_trial, design_toml, normalise_storage_url, open_storage,
                                      pareto_table, run_study, study_name, trials_table)

__all__ = [
    "AnalyticEvaluator", "EvaluationCache", "EvaluationError", "Evaluator", "LTCAEvaluator",
    "OptimizationError",
    "OptimizationResult", "Problem", "SearchSpace", "best_trial", "compare_with_grid",
    "design_toml", "evaluate_grid", "evaluator_for_experiment", "grid_best",
    "normalise_storage_url", "open_storage", "optimize_experiment", "pareto_table", "run_study",
    "study_name", "trials_table", "design_from_table", "optimum_table", "with_optimum",
]
