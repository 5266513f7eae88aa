"""The optimiser on the real LTCA (gear_core.ltca). A short study on the paper case: the base
design scores 3.0 (eq. 1), the optimiser improves on it, and the trials table carries the LTCA's
figures. (How our optimum compares with the paper's Table 4 / 5 is a validation question, not
asserted here.)"""

from __future__ import annotations

import pytest

from gear_core.config import load_experiment
from gear_core.optimize import LTCAEvaluator, Problem, evaluator_for_experiment, run_study, trials_table

from helpers import EXPERIMENT as PAPER


def test_short_study_on_the_ltca(tmp_path, monkeypatch):
    monkeypatch.setenv("GEARCORE_STORE", str(tmp_path / "store"))
    exp = load_experiment(PAPER)
    evaluator = evaluator_for_experiment(exp)
    assert isinstance(evaluator, LTCAEvaluator)
    prob = Problem.from_experiment(exp, evaluator)
    assert prob.score(0, 0.0, prob.base_values).objective == pytest.approx(3.0)
    assert all(v > 0 for v in prob.reference_um.values())
    paper = prob.evaluate(6, 0.83)           # Table 4 design: evaluated, finite, cached
    assert 0 < paper.objective < 100 and (6, 83) in prob.cache
    study = run_study(prob, n_trials=24, seed=2022, storage=f"journal:{tmp_path / 's.log'}",
                      population_size=8)
    table = trials_table(study, prob)
    assert (table["state"] == "COMPLETE").all()
    assert study.best_value < 3.0
    assert study.best_value == pytest.approx(table.loc[table["state"] == "COMPLETE", "objective"].min())
    assert table["max_contact_pressure_mpa"].gt(0).all()
