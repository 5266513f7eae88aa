"""Configurable resources: the experiment file and the artefact store.

Relative paths are taken from the project root (the checkout holding ``pipelines/``), so the
code location works from any working directory. Defaults: the paper case, and the store root
of :func:`gear_core.store.root` (env ``GEARCORE_STORE`` or ``<project>/data/store``).
Environment overrides: ``GEARCORE_EXPERIMENT`` (experiment file), ``GEARCORE_STORE``.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import dagster as dg

from gear_core import store
from gear_core.config import Experiment, load_experiment

PROJECT_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_EXPERIMENT = "experiments/paper_2022/gear_set.toml"


def project_path(path: str | os.PathLike) -> Path:
    p = Path(path).expanduser()
    return p if p.is_absolute() else PROJECT_ROOT / p


class ExperimentResource(dg.ConfigurableResource):
    """The experiment TOML file the assets are computed for."""

    path: str = DEFAULT_EXPERIMENT

    def file(self) -> Path:
        return project_path(self.path)

    def load(self) -> Experiment:
        return load_experiment(self.file())

    def content_hash(self) -> str:
        return hashlib.sha256(self.file().read_bytes()).hexdigest()


class StoreResource(dg.ConfigurableResource):
    """The versioned Parquet store (root None: env GEARCORE_STORE or <project>/data/store)."""

    root: str | None = None

    def path(self) -> Path:
        return store.root(None if self.root is None else project_path(self.root))

    def write_file(self, asset: str, version: str, name: str, data) -> store.FileResult:
        return store.write_file(asset, version, name, data, store_root=self.path())

    def write_figure(self, asset: str, version: str, name: str, fig) -> store.FileResult:
        return store.write_figure(asset, version, name, fig, store_root=self.path())


def default_resources() -> dict:
    from .io_manager import GearStoreIOManager

    root = os.environ.get("GEARCORE_STORE") or None
    return {
        "experiment_file": ExperimentResource(path=os.environ.get("GEARCORE_EXPERIMENT", DEFAULT_EXPERIMENT)),
        "store": StoreResource(root=root),
        "io_manager": GearStoreIOManager(root=root),
    }
