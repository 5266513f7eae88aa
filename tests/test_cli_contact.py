"""`gearcore tca` and `gearcore ltca` through `python -m gear_core` in a subprocess."""

import json
import os
import subprocess
import sys

from helpers import EXPERIMENT, ROOT


def run(*args, store):
    env = {**os.environ, "GEARCORE_STORE": str(store)}
    return subprocess.run([sys.executable, "-m", "gear_core", *map(str, args)], capture_output=True,
                          text=True, cwd=ROOT, timeout=300, env=env)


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


def test_ltca_json_keys_and_compliance_cached_in_the_store(tmp_path):
    res = run("ltca", EXPERIMENT, "--design", "paper_optimum", "--json", store=tmp_path)
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert isinstance(out["elapsed_s"], float)
    for cond in out["conditions"].values():
        for key in ("pplte_um", "pplte_elastic_um", "mean_mesh_stiffness_n_per_m",
                    "max_contact_pressure_mpa", "max_pair_load_n"):
            assert isinstance(cond[key], float) and cond[key] > 0
    assert list((tmp_path / "tooth_compliance").glob("*.parquet"))
    # a second run with another micro-geometry reuses the cached compliance
    again = run("ltca", EXPERIMENT, "--design", "original", "--json", store=tmp_path)
    assert again.returncode == 0, again.stderr
    assert len(list((tmp_path / "tooth_compliance").glob("*.parquet"))) == 1


def test_unknown_design_exits_2_with_one_line(tmp_path):
    res = run("ltca", EXPERIMENT, "--design", "nope", store=tmp_path)
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "nope" in res.stderr and "--design" in res.stderr
