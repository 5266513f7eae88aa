"""The `make run` driver (pipelines.run) on a toy chain of partitioned assets with the platform's
store IO manager: missing assets run in one wave, a second pass recomputes nothing, an input that
changed reruns its readers, and one that recomputes to identical content stops there. A file the
commands refuse is one line naming the file and the key, exit status 2, before any run."""

from pathlib import Path

import dagster as dg
import pandas as pd

from pipelines.io_manager import GearStoreIOManager, versioned
from pipelines.run import Runner
from pipelines.sensors import Pending

from helpers import EXPERIMENT, experiment_with

CALLS: list[str] = []
P = dg.DynamicPartitionsDefinition(name="experiments")


def _toy_defs(src_file: Path, store_root: Path) -> dg.Definitions:
    @dg.asset(partitions_def=P, code_version="1")
    def parsed() -> dg.Output:
        CALLS.append("parsed")
        return versioned(pd.DataFrame({"value": [float(v) for v in src_file.read_text().split()]}))

    @dg.asset(partitions_def=P, code_version="1")
    def rounded(parsed: pd.DataFrame) -> dg.Output:
        CALLS.append("rounded")
        return versioned(parsed.round(0))

    @dg.asset(partitions_def=P, code_version="1")
    def costly(rounded: pd.DataFrame) -> dg.Output:
        CALLS.append("costly")
        return versioned(rounded * 2)

    return dg.Definitions(assets=[parsed, rounded, costly], resources={"io_manager": GearStoreIOManager(root=str(store_root))})


def _parse(defs, instance):
    """What the file sensor does for an experiment file: its first asset materialised again."""
    job = defs.resolve_implicit_global_asset_job_def()
    assert job.execute_in_process(instance=instance, asset_selection=[dg.AssetKey("parsed")], partition_key="x").success


def _bring(defs, instance, keys=("parsed", "rounded", "costly")):
    runner = Runner(defs, instance)
    CALLS.clear()
    runner.bring_up_to_date("toy", [dg.AssetKey(k) for k in keys], "x", Pending())
    assert runner.summary([]) == 0
    return runner


def test_runner_recomputes_only_what_changed(tmp_path):
    src = tmp_path / "input.txt"
    src.write_text("1.2 2.6")
    defs = _toy_defs(src, tmp_path / "store")
    with dg.DagsterInstance.ephemeral() as instance:      # in memory: the runs' events are the cost here
        instance.add_dynamic_partitions("experiments", ["x"])
        _bring(defs, instance)
        assert CALLS == ["parsed", "rounded", "costly"]
        assert len(instance.get_runs()) == 1                       # all missing: one wave, one run

        _bring(defs, instance)
        assert CALLS == []                                         # nothing changed

        src.write_text("1.4 2.6")                                  # new content, same rounding
        _parse(defs, instance)
        runner = _bring(defs, instance)
        assert CALLS == ["rounded"]                                # costly: its input is identical
        assert {k.to_user_string() for k, _ in runner.done} == {"rounded"}

        src.write_text("3.4 2.6")
        _parse(defs, instance)
        _bring(defs, instance)
        assert CALLS == ["rounded", "costly"]                      # two waves: costly waited for rounded


def test_make_run_with_a_bad_file_is_one_line_and_runs_nothing(tmp_path, monkeypatch, capsys):
    from pipelines import run

    folder = tmp_path / "experiments"
    folder.mkdir()
    bad = experiment_with(folder, ("amount_um = 6.0, length_mm = 0.83", "amount_um = 6.0, length_mm = 8.0"))
    twin = folder / "twin.toml"
    (folder / "first.toml").write_text(EXPERIMENT.read_text().replace('"paper-2022-high-speed"', '"twin"'))
    twin.write_text(EXPERIMENT.read_text().replace('"paper-2022-high-speed"', '"twin"'))
    home = tmp_path / "home"
    home.mkdir()
    (home / "dagster.yaml").write_text("telemetry:\n  enabled: false\n")
    for key, value in {"GEARCORE_EXPERIMENT_DIRS": str(folder), "DAGSTER_HOME": str(home),
                       "GEARCORE_STORE": str(tmp_path / "store")}.items():
        monkeypatch.setenv(key, value)
    assert run.main([]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2
    assert str(bad) in err[1] and "tip_relief.length_mm: 8 mm" in err[1]
    assert "meta.name 'twin' is given by 2 files" in err[0] and str(twin) in err[0]
    with dg.DagsterInstance.from_config(str(home)) as instance:
        assert instance.get_runs() == []
