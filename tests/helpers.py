"""Paths shared by the tests (importable as ``helpers``: tests/conftest.py puts tests/ on sys.path)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENT = ROOT / "experiments" / "paper_2022" / "gear_set.toml"   # the paper's gear set
RIG_SAMPLE = ROOT / "tests" / "data" / "rig_sample"
