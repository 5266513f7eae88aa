"""gear_core.store on real Parquet files in a temporary store."""

import json
import multiprocessing as mp
import os

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from gear_core import store


def table(n=5, offset=0.0):
    return pd.DataFrame({
        "design": ["original"] * n,
        "position": np.arange(n),
        "lte_um": np.linspace(0, 1, n) + offset,
        "stiffness_n_per_m": np.full(n, 3.1e8),
        "speed_rpm": np.full(n, 3000.0),
    })


def test_root_from_env(tmp_store):
    assert store.root() == tmp_store.resolve()


def test_write_load_roundtrip_and_layout(tmp_store):
    df = table()
    res = store.write("ltca", df, code_version="1", inputs={"experiment": "abc"}, run_id="r1")
    assert res.path == tmp_store.resolve() / "ltca" / f"{res.version}.parquet"
    assert res.path.exists() and not res.reused and res.rows == 5
    pd.testing.assert_frame_equal(store.load("ltca"), df)
    pd.testing.assert_frame_equal(pd.read_parquet(res.path), df)
    assert store.latest("ltca") == res.version
    # no temporary files left behind
    assert [p.name for p in (tmp_store / "ltca").iterdir()] == [res.path.name]


def test_same_content_same_version_no_rewrite(tmp_store):
    first = store.write("ltca", table(), code_version="1")
    mtime = os.stat(first.path).st_mtime_ns
    again = store.write("ltca", table(), code_version="2", run_id="other")
    assert again.version == first.version and again.reused
    assert os.stat(first.path).st_mtime_ns == mtime
    # provenance in the file is the first writer's (the file is immutable)
    assert store.read_info("ltca")["code_version"] == "1"
    other = store.write("ltca", table(offset=1e-9))
    assert other.version != first.version and not other.reused
    assert len(list((tmp_store / "ltca").glob("*.parquet"))) == 2


def test_latest_follows_the_most_recent_write(tmp_store):
    a = store.write("geo", table())
    b = store.write("geo", table(offset=1.0))
    assert store.latest("geo") == b.version
    store.write("geo", table())
    assert store.latest("geo") == a.version
    pd.testing.assert_frame_equal(store.load("geo", b.version), table(offset=1.0))


def test_manifest_rows(tmp_store):
    a = store.write("a", table(), code_version="v1", inputs={"experiment": "e1"}, run_id="run-1")
    store.write("b", table(3), inputs={"a": a.version})
    store.write("a", table())
    m = store.manifest()
    assert list(m.columns) == store.MANIFEST_COLUMNS
    assert list(m["asset"]) == ["a", "b", "a"]
    assert list(m["reused"]) == [False, False, True]
    assert list(m["rows"]) == [5, 3, 5]
    assert m.loc[0, "code_version"] == "v1" and m.loc[0, "run_id"] == "run-1"
    assert json.loads(m.loc[1, "inputs"]) == {"a": a.version}
    assert pd.Timestamp(m.loc[0, "created_utc"]).tzinfo is not None
    # the manifest is Parquet itself, paths in it are relative to the store tmp_store
    raw = pd.read_parquet(tmp_store / "manifest.parquet")
    assert raw.loc[0, "path"] == f"a/{a.version}.parquet"
    # plain pandas on the manifest's paths
    pd.testing.assert_frame_equal(pd.read_parquet(m.loc[0, "path"]), table())


def test_schema_metadata_units_and_provenance(tmp_store):
    res = store.write("ltca", table(), code_version="7", inputs={"x": "y"}, run_id="rid",
                      metadata={"note": "paper case"}, units={"position": "1"})
    meta = json.loads(pq.read_schema(res.path).metadata[b"gearcore"])
    assert meta["units"] == {"lte_um": "um", "stiffness_n_per_m": "N/m", "speed_rpm": "rpm",
                             "position": "1"}
    assert meta["version"] == res.version and meta["code_version"] == "7"
    assert meta["inputs"] == {"x": "y"} and meta["run_id"] == "rid"
    assert meta["metadata"] == {"note": "paper case"}
    assert store.units_of("ltca")["lte_um"] == "um"


def test_column_units_suffixes():
    u = store.column_units(["x_mm", "nx", "pressure_mpa", "frequency_hz", "acc_mps2", "angle_rad",
                            "tilt_deg", "time_s", "mass_kg", "load_n", "k_n_per_m", "design"])
    assert u == {"x_mm": "mm", "pressure_mpa": "MPa", "frequency_hz": "Hz", "acc_mps2": "m/s^2",
                 "angle_rad": "rad", "tilt_deg": "deg", "time_s": "s", "mass_kg": "kg",
                 "load_n": "N", "k_n_per_m": "N/m"}


def test_version_of_predicts_write(tmp_store):
    df = table()
    assert store.version_of(df) == store.write("t", df).version
    assert store.version_of(df, metadata={"a": 1}) != store.version_of(df)


def test_errors(tmp_store):
    with pytest.raises(store.StoreError, match="no versions of asset 'missing'"):
        store.load("missing")
    store.write("t", table())
    with pytest.raises(store.StoreError, match="no version 'deadbeef'"):
        store.load("t", "deadbeef")
    with pytest.raises(store.StoreError, match="bad asset name"):
        store.write("../evil", table())
    with pytest.raises(store.StoreError, match="DataFrame"):
        store.write("t", {"a": [1]})


def test_files_beside_are_immutable(tmp_store):
    res = store.write("tooth_surfaces", table())
    f1 = store.write_file("tooth_surfaces", res.version, "pinion.stl", b"solid a")
    assert f1.path == tmp_store.resolve() / "tooth_surfaces" / res.version / "pinion.stl"
    assert not f1.reused
    assert store.write_file("tooth_surfaces", res.version, "pinion.stl", b"solid a").reused
    f3 = store.write_file("tooth_surfaces", res.version, "pinion.stl", b"solid b")
    assert f3.path != f1.path and f1.path.read_bytes() == b"solid a" and f3.path.read_bytes() == b"solid b"

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    png = store.write_figure("tooth_surfaces", res.version, "profile", fig)
    plt.close(fig)
    assert png.path.name == "profile.png" and png.path.read_bytes()[:4] == b"\x89PNG"


def _writer(args):
    root, worker, n = args
    os.environ["GEARCORE_STORE"] = root
    for i in range(n):
        store.write("shared", table(3, offset=worker * 1000 + i), run_id=f"w{worker}-{i}")
    return worker


def test_concurrent_writers_do_not_lose_manifest_rows(tmp_store):
    workers, per_worker = 4, 12
    ctx = mp.get_context("spawn")
    with ctx.Pool(workers) as pool:
        pool.map(_writer, [(str(tmp_store), w, per_worker) for w in range(workers)])
    m = store.manifest()
    assert len(m) == workers * per_worker
    assert set(m["run_id"]) == {f"w{w}-{i}" for w in range(workers) for i in range(per_worker)}
    assert m["version"].nunique() == workers * per_worker
    for p in m["path"]:
        assert len(pd.read_parquet(p)) == 3
