"""Fixtures shared by the tests."""

import pytest


@pytest.fixture
def tmp_store(tmp_path, monkeypatch):
    """An empty store under tmp_path, selected through GEARCORE_STORE."""
    monkeypatch.setenv("GEARCORE_STORE", str(tmp_path / "store"))
    return tmp_path / "store"
