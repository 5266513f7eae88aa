"""The tolerance analysis of an experiment: the designs it names, under its ``[tolerances]``."""

from __future__ import annotations

import pandas as pd

from ..config import Experiment
from .analysis import SENSITIVITY_SAMPLES, ToleranceResult, analyse_design
from .monte_carlo import ToleranceModel


def has_tolerances(exp: Experiment) -> bool:
    """Whether the file has a ``[tolerances]`` table. Without one there is nothing to analyse (every
    deviation defaults to none): ``gearcore tolerance`` refuses the file and the tolerance assets are
    empty."""
    return "tolerances" in exp.model_fields_set


def design_of(exp: Experiment, name: str):
    if name not in exp.designs:
        raise ValueError(f"{exp.source}: --design: no design {name!r} (designs: {', '.join(exp.designs)})")
    return exp.designs[name]


def analyse(exp: Experiment, design_name: str, compliance=None, samples: int | None = None, seed: int | None = None,
            sensitivity_samples: int = SENSITIVITY_SAMPLES, model: ToleranceModel | None = None) -> ToleranceResult:
    """Monte Carlo LTCA of one design of the experiment (``[tolerances] samples`` and ``seed``
    unless given)."""
    design = design_of(exp, design_name)
    model = model or ToleranceModel.from_experiment(exp, compliance)
    tol = exp.tolerances
    return analyse_design(model, design, design_name, int(samples or tol.samples),
                          int(tol.seed if seed is None else seed), sensitivity_samples)


def tolerance_tables(exp: Experiment, design_names, compliance=None, samples: int | None = None,
                     seed: int | None = None) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The (samples, summary, sensitivity) tables of the named designs, on the same samples
    (:mod:`.analysis` gives their columns); the contact model and the assembly nodes are built
    once for all of them."""
    model = ToleranceModel.from_experiment(exp, compliance)
    results = [analyse(exp, name, samples=samples, seed=seed, model=model) for name in design_names]
    return tuple(pd.concat([getattr(r, t) for r in results], ignore_index=True)
                 for t in ("samples", "summary", "sensitivity"))
