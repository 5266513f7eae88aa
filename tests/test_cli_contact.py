"""`gearcore tca`, `gearcore ltca` and `gearcore load-sweep`: each command runs once through
`python -m gear_core` in a subprocess (the entry point), the other checks call
gear_core.cli.main in-process (the same parser and functions, without an interpreter start)."""

import json
import logging
import os
import subprocess
import sys

import pytest

from gear_core.cli import main

from helpers import EXPERIMENT, ROOT


def run(*args, store):
    env = {**os.environ, "GEARCORE_STORE": str(store)}
    return subprocess.run([sys.executable, "-m", "gear_core", *map(str, args)], capture_output=True,
                          text=True, cwd=ROOT, timeout=300, env=env)


def cli(capsys, *args):
    """``gearcore ARGS`` in-process: exit code, stdout, stderr."""
    rc = main([*map(str, args)])
    captured = capsys.readouterr()
    return rc, captured.out, captured.err


def help_keys(capsys, command):
    """The JSON keys listed in ``gearcore COMMAND --help``."""
    with pytest.raises(SystemExit) as done:
        main([command, "--help"])
    assert done.value.code == 0
    out = capsys.readouterr().out
    return {line.split(":")[0].strip().split(".")[-1] for line in out.split("JSON keys")[1].splitlines()[1:]}


def test_tca_json_keys(tmp_path):
    res = run("tca", EXPERIMENT, "--design", "original", "--json", store=tmp_path)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert set(out["conditions"]) == {"ideal", "horizontal", "vertical"}
    for cond in out["conditions"].values():
        assert isinstance(cond["ste_pp_um"], float) and isinstance(cond["contact_centre_offset_mm"], float)
    # crowning centres the pattern; the vertical misalignment moves it towards -z
    assert abs(out["conditions"]["ideal"]["contact_centre_offset_mm"]) < 1e-6
    assert out["conditions"]["vertical"]["contact_centre_offset_mm"] < -0.1


def test_ltca_json_keys_and_compliance_cached_in_the_store(tmp_store, capsys, caplog, monkeypatch,
                                                           shared_compliance):
    """On an empty store the command builds the tooth compliance once and stores it; a second run
    with another design reads it back. The build returns the paper pair's compliance of the
    shared_compliance fixture (the same build_tooth_compliance on the same pair and slices; the
    build itself is tested in tests/test_compliance.py), so the caching is checked without a
    second build of the FE models."""
    from gear_core import cache
    from gear_core.config import load_experiment

    exp = load_experiment(EXPERIMENT)
    compliance = shared_compliance(exp)
    builds = []

    def build(pair, youngs_modulus_pa, poisson_ratio, face_slices, *args, **kwargs):
        builds.append((pair.pinion.teeth, pair.gear.teeth, youngs_modulus_pa, poisson_ratio, face_slices))
        return compliance

    monkeypatch.setattr(cache, "build_tooth_compliance", build)
    caplog.set_level(logging.INFO, logger="gearcore")
    rc, stdout, err = cli(capsys, "ltca", EXPERIMENT, "--design", "paper_optimum", "--json")
    assert rc == 0, err
    out = json.loads(stdout)
    assert isinstance(out["elapsed_s"], float)
    for cond in out["conditions"].values():
        for key in ("pplte_um", "pplte_elastic_um", "mean_mesh_stiffness_n_per_m", "max_contact_pressure_mpa",
                    "max_pair_load_n", "single_pair_stiffness_n_per_mm_um",
                    "mesh_stiffness_n_per_mm_um", "iso_single_pair_stiffness_n_per_mm_um",
                    "iso_mesh_stiffness_n_per_mm_um"):
            assert isinstance(cond[key], float) and cond[key] > 0
        assert cond["tip_edge_load_share"] == 0.0 and cond["corner_contact"] is False   # relieved tips
        assert 0.0 <= cond["max_edge_pressure_mpa"] < cond["max_contact_pressure_mpa"]   # crowned: ends unloaded
        assert "max_corner_pressure_mpa" not in cond
    # the first run built the compliance of the file's pair and stored it
    assert builds == [(20, 58, *exp.elastic_constants(), exp.ltca.face_slices)]
    assert "building the tooth compliance" in caplog.text
    stored = list((tmp_store / "tooth_compliance").glob("*.parquet"))
    assert stored
    # a second run with another micro-geometry reuses the cached compliance: no build, no new file
    caplog.clear()
    rc, _, err = cli(capsys, "ltca", EXPERIMENT, "--design", "original", "--json")
    assert rc == 0, err
    assert "building the tooth compliance" not in caplog.text and len(builds) == 1
    assert list((tmp_store / "tooth_compliance").glob("*.parquet")) == stored and len(stored) == 1
    # --help lists every key the command prints
    keys = set(out) | {k for cond in out["conditions"].values() for k in cond}
    assert keys - {"conditions"} <= help_keys(capsys, "ltca")


def test_tca_help_lists_its_json_keys(tmp_store, capsys):
    rc, stdout, err = cli(capsys, "tca", EXPERIMENT, "--design", "original", "--json")
    assert rc == 0, err
    out = json.loads(stdout)
    keys = set(out) | {k for cond in out["conditions"].values() for k in cond}
    assert keys - {"conditions"} <= help_keys(capsys, "tca")


def test_load_sweep_json(tmp_store, capsys, seed_compliance):
    from gear_core.config import load_experiment

    seed_compliance(load_experiment(EXPERIMENT))        # the sweep is checked here, the compliance cache above
    rc, stdout, err = cli(capsys, "load-sweep", EXPERIMENT, "--design", "paper_optimum", "--torques-nmm", "100,329,900",
                          "--json")
    assert rc == 0, err
    out = json.loads(stdout)
    assert out["torques_nmm"] == [100.0, 329.0, 900.0]
    assert set(out["conditions"]) == {"ideal", "horizontal", "vertical"}
    for cond in out["conditions"].values():
        for key in ("pplte_um", "pplte_elastic_um", "mean_mesh_stiffness_n_per_m", "max_contact_pressure_mpa"):
            assert len(cond[key]) == 3 and all(v > 0 for v in cond[key])
        assert cond["max_contact_pressure_mpa"] == sorted(cond["max_contact_pressure_mpa"])   # grows with load
    keys = set(out) | {k for cond in out["conditions"].values() for k in cond}
    assert keys - {"conditions"} <= help_keys(capsys, "load-sweep")
    bad = run("load-sweep", EXPERIMENT, "--design", "paper_optimum", "--torques-nmm", "100,-3", store=tmp_store)
    assert bad.returncode == 2 and "--torques-nmm" in bad.stderr


def test_unknown_design_exits_2_with_one_line(tmp_path):
    res = run("ltca", EXPERIMENT, "--design", "nope", store=tmp_path)
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "nope" in res.stderr and "--design" in res.stderr
