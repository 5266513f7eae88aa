"""The gearcore code location: everything defined in the modules of ``pipelines.assets``.

Assets, asset checks, sensors, schedules and jobs at module scope of every module under
``pipelines/assets/`` are collected automatically (a new domain module needs no edit here),
plus the platform's resources and an automation sensor that runs by default (Dagster's own
default sensor is stopped by default), which evaluates the assets' automation conditions.
"""

from __future__ import annotations

import importlib
import pkgutil

import dagster as dg

from . import assets as _assets_pkg
from dagster._core.definitions.unresolved_asset_job_definition import UnresolvedAssetJobDefinition

from .resources import default_resources


def asset_modules() -> list:
    return [importlib.import_module(f"{_assets_pkg.__name__}.{m.name}")
            for m in sorted(pkgutil.iter_modules(_assets_pkg.__path__), key=lambda m: m.name)
            if not m.name.startswith("_")]


automation_sensor = dg.AutomationConditionSensorDefinition(
    "gearcore_automation", target=dg.AssetSelection.all(),
    default_status=dg.DefaultSensorStatus.RUNNING, minimum_interval_seconds=30,
    description="Evaluates the assets' automation conditions (eager cheap assets, code-version changes).",
)



def _collect(modules, kinds) -> list:
    found, seen = [], set()
    for module in modules:
        for value in vars(module).values():
            if isinstance(value, kinds) and id(value) not in seen:
                seen.add(id(value))
                found.append(value)
    return found


_modules = asset_modules()
defs = dg.Definitions(
    assets=dg.load_assets_from_modules(_modules),
    asset_checks=dg.load_asset_checks_from_modules(_modules),
    sensors=[automation_sensor, *_collect(_modules, dg.SensorDefinition)],
    schedules=_collect(_modules, dg.ScheduleDefinition),
    jobs=_collect(_modules, (dg.JobDefinition, UnresolvedAssetJobDefinition)),
    resources=default_resources(),
)
