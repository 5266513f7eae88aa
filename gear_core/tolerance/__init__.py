"""Robust design under manufacturing and assembly tolerances: Monte Carlo LTCA over the
``[tolerances]`` distribution (monte_carlo), its random inputs (inputs), the assembly deviations
from exact separations at a few nodes (assembly), the sample designs (design), pitch deviations
(pitch), Sobol indices (sensitivity), the tables of an analysis (analysis, experiment) and the
figures (figures, imported on its own: it loads matplotlib). See docs/tolerances.md."""

from .analysis import ToleranceResult, analyse_design
from .experiment import analyse, has_tolerances, tolerance_tables
from .monte_carlo import ToleranceModel

__all__ = ["ToleranceModel", "ToleranceResult", "analyse", "analyse_design", "has_tolerances", "tolerance_tables"]
