"""Geometry assets materialised into a temporary store, read back with pandas."""

import json
from pathlib import Path

import dagster as dg
import pytest

from gear_core import store

from helpers import EXPERIMENT


def resources(root, experiment=EXPERIMENT):
    from pipelines.io_manager import GearStoreIOManager
    from pipelines.resources import ExperimentResource, StoreResource

    return {"experiment_file": ExperimentResource(path=str(experiment)),
            "store": StoreResource(root=str(root)), "io_manager": GearStoreIOManager(root=str(root))}


def geometry_assets():
    from pipelines.assets import geometry

    return [geometry.experiment, geometry.tooth_geometry, geometry.tooth_surfaces, geometry.tooth_surfaces_sane]


def test_definitions_load():
    from pipelines.definitions import defs

    keys = {k.to_user_string() for k in defs.resolve_asset_graph().get_all_asset_keys()}
    assert {"experiment", "tooth_geometry", "tooth_surfaces"} <= keys
    assert defs.resolve_all_job_defs()
    sensor = defs.resolve_sensor_def("gearcore_automation")
    assert sensor.default_status == dg.DefaultSensorStatus.RUNNING


def test_materialize_geometry_into_a_temporary_store(tmp_store):
    instance = dg.DagsterInstance.ephemeral()
    result = dg.materialize(geometry_assets(), resources=resources(tmp_store), instance=instance)
    assert result.success
    assert all(e.passed for e in result.get_asset_check_evaluations())

    # pandas users read the artefacts back
    exp_table = store.load("experiment", store_root=tmp_store)
    assert exp_table.set_index("key").loc["pinion.teeth", "number"] == 20
    assert "file.sha256" in set(exp_table.key)

    geo = store.load("tooth_geometry", store_root=tmp_store)
    assert set(geo.design) == {"original", "paper_optimum"} and set(geo.member) == {"pinion", "gear"}
    relief = geo[(geo.design == "paper_optimum") & (geo.member == "pinion")].deviation_um.max()
    assert relief == pytest.approx(6.0)

    surf = store.load("tooth_surfaces")           # via GEARCORE_STORE
    assert len(surf) == 2 * 2 * 2 * 200 * 41
    assert {"x_mm", "y_mm", "z_mm", "nx", "ny", "nz", "deviation_um"} <= set(surf.columns)

    # manifest, lineage and metadata
    m = store.manifest(store_root=tmp_store)
    assert list(m.asset) == ["experiment", "tooth_geometry", "tooth_surfaces"]
    inputs = json.loads(m.set_index("asset").loc["tooth_surfaces", "inputs"])
    assert inputs == {"experiment": store.latest("experiment", store_root=tmp_store)}
    assert set(m.code_version) == {"1"}

    mat = result.asset_materializations_for_node("tooth_surfaces")[0]
    assert mat.metadata["version"].value == store.latest("tooth_surfaces")
    assert mat.metadata["rows"].value == len(surf)
    for design in ("original", "paper_optimum"):
        for member in ("pinion", "gear"):
            stl = Path(mat.metadata[f"stl/{design}/{member}"].value)
            assert stl.exists() and stl.parent.name == mat.metadata["version"].value
            assert stl.stat().st_size > 84
    geo_mat = result.asset_materializations_for_node("tooth_geometry")[0]
    assert geo_mat.metadata["pair/contact_ratio"].value == pytest.approx(1.668, abs=1e-3)
    assert Path(geo_mat.metadata["figure"].value).read_bytes()[:4] == b"\x89PNG"
    # the Dagster data version is the store version
    ev = instance.get_latest_materialization_event(dg.AssetKey("tooth_geometry"))
    assert ev.asset_materialization.tags["dagster/data_version"] == store.latest("tooth_geometry")

    # a second run with nothing changed reuses every file
    again = dg.materialize(geometry_assets(), resources=resources(tmp_store), instance=instance)
    assert again.success
    m2 = store.manifest(store_root=tmp_store)
    assert m2["reused"].iloc[3:].all() and len(m2) == 6
    assert len(list((tmp_store / "tooth_surfaces").glob("*.parquet"))) == 1
    assert len(list((tmp_store / "tooth_surfaces").glob("*/*.stl"))) == 4


def test_bad_experiment_fails_naming_the_key(tmp_store, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(EXPERIMENT.read_text().replace("teeth = 20", "teeth = 2"))
    from pipelines.assets import geometry

    with pytest.raises(ValueError, match="pinion.teeth"):
        dg.materialize([geometry.experiment], resources=resources(tmp_store, bad))
