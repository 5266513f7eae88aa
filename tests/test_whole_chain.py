"""The whole asset chain materialised into a temporary store on a reduced case: geometry, TCA,
compliance, the tip-relief optimisation (small search space), LTCA of every design including the
optimiser's `optimum`, dynamics, the rig sample campaign, the comparison and the report; then
read back with pandas."""

import json
import shutil

import dagster as dg
import pandas as pd

from gear_core import rig as rig_core
from gear_core import store

from helpers import EXPERIMENT, RIG_SAMPLE


def reduced_experiment(tmp_path, rig_folder):
    text = EXPERIMENT.read_text()
    for old, new in [
        ('folder = "data/rig/paper_2022"', f'folder = "{rig_folder.as_posix()}"'),
        ("speeds_rpm = { start = 300, stop = 30000, step = 300 }", "speeds_rpm = { start = 3000, stop = 30000, step = 3000 }"),
        ("tip_relief_amount_um = { low = 5, high = 30, step = 1 }", "tip_relief_amount_um = { low = 5, high = 6, step = 1 }"),
        ("tip_relief_length_mm = { low = 0.5, high = 2.0 }", "tip_relief_length_mm = { low = 1.0, high = 1.2 }"),
        ("trials = 2000", "trials = 30"),
    ]:
        assert old in text, old
        text = text.replace(old, new)
    text += "\n[ltca]\npositions = 16\nface_slices = 8\nprofile_points = 60\n"
    path = tmp_path / "reduced.toml"
    path.write_text(text)
    return path


def test_materialise_the_whole_chain(tmp_path):
    from pipelines.definitions import all_assets, defs
    from pipelines.io_manager import GearStoreIOManager
    from pipelines.resources import ExperimentResource, StoreResource

    folder = tmp_path / "campaign"
    shutil.copytree(RIG_SAMPLE, folder)
    root = tmp_path / "store"
    resources = {"experiment_file": ExperimentResource(path=str(reduced_experiment(tmp_path, folder))),
                 "store": StoreResource(root=str(root)), "io_manager": GearStoreIOManager(root=str(root))}
    instance = dg.DagsterInstance.ephemeral()
    graph = defs.resolve_asset_graph()
    assets = all_assets                       # the code location's assets, without its resources
    keys = rig_core.list_recordings(folder)
    instance.add_dynamic_partitions("rig_recordings", keys)
    for key in keys:
        assert dg.materialize(assets, selection=["rig_recordings"], partition_key=key,
                              resources=resources, instance=instance).success
    everything = [k for k in graph.materializable_asset_keys if k.to_user_string() != "rig_recordings"]
    result = dg.materialize(assets, selection=everything, resources=resources, instance=instance)
    assert result.success
    done = {e.asset_key.to_user_string() for e in result.get_asset_materialization_events()}
    assert {"tooth_surfaces", "tca", "ltca", "optimum_design", "dynamic_summary", "test_vs_simulation",
            "report"} <= done

    # every stored table reads back with pandas, units in the schema
    manifest = store.manifest(store_root=root)
    for path in manifest["path"]:
        assert isinstance(pd.read_parquet(path), pd.DataFrame)
    # the optimiser's design reaches the later stages
    ltca = store.load("ltca", store_root=root)
    assert {"original", "paper_optimum", "optimum"} <= set(ltca["design"])
    dynamics = store.load("dynamic_summary", store_root=root)
    assert "optimum" in set(dynamics["design"])
    optimum = store.load("optimum_design", store_root=root)
    assert set(optimum["tip_relief_amount_um"].dropna()) <= {5.0, 6.0}
    report = store.versions("report", store_root=root)
    assert json.loads(report["inputs"].iloc[-1]) is not None
