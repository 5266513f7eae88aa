"""The gearcore code location: everything defined in the modules of ``pipelines.assets``.

Assets, asset checks, sensors, schedules and jobs at module scope of every module under
``pipelines/assets/`` are collected automatically (a new domain module needs no edit here),
plus the platform pieces:

- :mod:`pipelines.sources`: the observed sources ``experiment_toml`` and ``rig_folder`` (data
  version = content hash), the ``observe_sources`` job and its 10-minute schedule;
- :mod:`pipelines.automation`: the automation policy (eager cheap assets with code-version
  changes, cron for the studies and the dynamic sweep), filled in where an asset declares no
  condition, and the automation sensor ``gearcore_automation`` that runs by default (Dagster's
  own default sensor is stopped by default), and ``gearcore_study_automation`` for the Optuna
  studies, whose runs carry the ``gearcore/study`` tag (one study at a time, dagster.yaml);
- :mod:`pipelines.checks`: cross-domain asset checks (optimum vs grid, paper bands, ...);
- the platform's resources.
"""

from __future__ import annotations

import importlib
import pkgutil

import dagster as dg
from dagster._core.definitions.unresolved_asset_job_definition import UnresolvedAssetJobDefinition

from . import assets as _assets_pkg
from . import checks as _checks
from . import sources as _sources
from .automation import apply_policy, automation_sensor, study_automation_sensor
from .resources import default_resources


def asset_modules() -> list:
    return [importlib.import_module(f"{_assets_pkg.__name__}.{m.name}")
            for m in sorted(pkgutil.iter_modules(_assets_pkg.__path__), key=lambda m: m.name)
            if not m.name.startswith("_")]


def _collect(modules, kinds) -> list:
    found, seen = [], set()
    for module in modules:
        for value in vars(module).values():
            if isinstance(value, kinds) and id(value) not in seen:
                seen.add(id(value))
                found.append(value)
    return found


_modules = asset_modules()
_platform = [_sources, _checks]
all_assets = apply_policy([*_sources.SOURCE_ASSETS, *dg.load_assets_from_modules(_modules)])
defs = dg.Definitions(
    assets=all_assets,
    asset_checks=dg.load_asset_checks_from_modules([*_modules, _checks]),
    sensors=[automation_sensor, study_automation_sensor, *_collect([*_modules, *_platform], dg.SensorDefinition)],
    schedules=_collect([*_modules, *_platform], dg.ScheduleDefinition),
    jobs=_collect([*_modules, *_platform], (dg.JobDefinition, UnresolvedAssetJobDefinition)),
    resources=default_resources(),
)
