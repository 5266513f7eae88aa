"""Versioned, content-addressed Parquet store, one folder per experiment (docs/storage.md).

Layout under the store root (env ``GEARCORE_STORE``, default ``<project>/data/store``)::

    <root>/manifest.parquet                                one row per write (append-only log)
    <root>/.manifest.lock                                  fcntl lock serialising manifest updates
    <root>/experiments/<experiment>/<asset>/<version>.parquet   an experiment's artefact
    <root>/experiments/<experiment>/<asset>/<version>/<name>    files beside it (PNG, STL, HTML)
    <root>/<asset>/<version>.parquet                       artefacts of no experiment (across
                                                           experiments, caches keyed by content)
    <root>/cache/<kind>/...                                content-keyed caches of gear_core (no
                                                           manifest row; e.g. the grid's evaluations)

The version is the first 16 hex digits of a SHA-256 over the table's data (Arrow IPC stream of
the table without the pandas metadata), its column units and the caller's ``metadata``. Two
experiments never share a file: the same content under two experiments is two files.
Provenance (experiment, code version, input versions, run id, time) is recorded in the manifest
and in the file's schema metadata, but is not part of the hash: writing the same content again
returns the same version, does not touch the file, and appends one manifest row (``reused =
True``), so the manifest is the full history and ``latest`` is the most recent write.

Files are written to a temporary name in the same directory, fsynced and renamed with
``os.replace`` while the store lock is held, so readers never see a partial file and an existing
version is never overwritten. Nothing is ever deleted.

Schema metadata key ``b"gearcore"`` holds JSON: asset, experiment, version, code_version,
inputs, run_id, created_utc, units (column -> unit, :mod:`gear_core.units`) and metadata.

pandas users::

    from gear_core import store
    store.experiments()                                  # the experiments the store holds
    df = store.load("ltca", experiment="paper-2022-high-speed")   # its latest version
    store.manifest()                                     # every write, with absolute paths
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import fcntl
import hashlib
import io
import json
import os
import re
import uuid
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from . import units

__all__ = [
    "StoreError", "WriteResult", "FileResult", "root", "write", "load", "latest", "path",
    "manifest", "versions", "experiments", "lineage", "read_info", "units_of", "column_units",
    "version_of", "write_file", "write_figure", "files_dir",
]

META_KEY = b"gearcore"
MANIFEST = "manifest.parquet"
LOCK = ".manifest.lock"
HASH_CHARS = 16
MANIFEST_COLUMNS = ["asset", "experiment", "version", "code_version", "inputs", "run_id", "created_utc",
                    "rows", "path", "reused"]
EXPERIMENTS_DIR = "experiments"
CACHE_DIR = "cache"            # caches keyed by their content (gear_core.optimize's grid evaluations)
_RESERVED = {MANIFEST.removesuffix(".parquet"), EXPERIMENTS_DIR, CACHE_DIR}
_NAME = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*(/[A-Za-z0-9_][A-Za-z0-9_.-]*)*$")
_FILE = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.-]*$")


class StoreError(ValueError):
    """A store operation that cannot be done (unknown asset or version, bad name, conflict)."""


@dataclass(frozen=True)
class WriteResult:
    """Outcome of :func:`write`: the version (content hash), the file, whether it existed."""

    asset: str
    version: str
    path: Path
    rows: int
    reused: bool

    def __str__(self) -> str:   # the version, so a WriteResult can stand where a hash is wanted
        return self.version


@dataclass(frozen=True)
class FileResult:
    path: Path
    reused: bool


# --------------------------------------------------------------------------- locations


def project_root() -> Path:
    """The checkout that holds this package (``gear_core/..``)."""
    return Path(__file__).resolve().parent.parent


def root(store_root=None) -> Path:
    """Store root: the argument, else env ``GEARCORE_STORE``, else ``<project>/data/store``."""
    if store_root is None:
        store_root = os.environ.get("GEARCORE_STORE") or project_root() / "data" / "store"
    return Path(store_root).expanduser().resolve()


def _check_asset(asset: str) -> str:
    if not isinstance(asset, str) or not _NAME.match(asset) or ".." in asset.split("/"):
        raise StoreError(f"store: bad asset name {asset!r} (letters, digits, _ . - and / only)")
    if asset.split("/")[0] in _RESERVED:
        raise StoreError(f"store: {asset!r} is reserved (names starting with {sorted(_RESERVED)})")
    return asset


def _check_experiment(experiment: str | None) -> str:
    """'' for no experiment, else the name checked to be usable as a folder name."""
    if experiment is None or experiment == "":
        return ""
    if not isinstance(experiment, str) or not _FILE.match(experiment):
        raise StoreError(f"store: bad experiment name {experiment!r} (letters, digits, _ . - only, "
                         "starting with a letter or digit)")
    return experiment


def _asset_dir(store: Path, asset: str, experiment: str) -> Path:
    return store / EXPERIMENTS_DIR / experiment / asset if experiment else store / asset


def path(asset: str, version: str = "latest", *, experiment: str | None = None, store_root=None) -> Path:
    """Absolute path of one version of an asset.

    ``latest`` is resolved through the manifest (see :func:`latest` for ``experiment=None``).
    A given version without ``experiment`` is looked up in the manifest: a version is a content
    hash, so every copy of it holds the same table (the most recent write's file is returned).
    """
    _check_asset(asset)
    experiment = _check_experiment(experiment)
    store = root(store_root)
    if version == "latest":
        experiment = experiment or _only_experiment(store, asset)
        version = latest(asset, experiment=experiment, store_root=store)
    elif not experiment:
        rows = _rows(store, asset, None)
        hit = rows[rows["version"] == version]
        if len(hit):
            experiment = str(hit["experiment"].iloc[-1])
    p = _asset_dir(store, asset, experiment) / f"{version}.parquet"
    if not p.exists():
        where = f" of experiment {experiment!r}" if experiment else ""
        raise StoreError(f"store: {asset}{where} has no version {version!r} ({p} does not exist)")
    return p


def files_dir(asset: str, version: str, *, experiment: str | None = None, store_root=None) -> Path:
    """Folder beside a version for its figures and binary files (not created). Without
    ``experiment``: the folder of the manifest's most recent write of that version, if any."""
    _check_asset(asset)
    experiment = _check_experiment(experiment)
    store = root(store_root)
    if not experiment:
        rows = _rows(store, asset, None)
        hit = rows[rows["version"] == version]
        if len(hit):
            experiment = str(hit["experiment"].iloc[-1])
    return _asset_dir(store, asset, experiment) / version


# --------------------------------------------------------------------------- units & hashing


def column_units(columns) -> dict[str, str]:
    """Units of the columns that have one (:func:`gear_core.units.column_units`)."""
    return units.column_units(columns)


def _to_table(df: pd.DataFrame) -> pa.Table:
    if not isinstance(df, pd.DataFrame):
        raise StoreError(f"store: expected a pandas DataFrame, got {type(df).__name__}")
    if any(not isinstance(c, str) for c in df.columns):
        raise StoreError("store: column names must be strings")
    if df.columns.has_duplicates:
        raise StoreError(f"store: duplicate column names {list(df.columns[df.columns.duplicated()])}")
    return pa.Table.from_pandas(df, preserve_index=None)


def _content_hash(table: pa.Table, units: dict, metadata: dict) -> str:
    h = hashlib.sha256()
    sink = io.BytesIO()
    bare = table.replace_schema_metadata(None).combine_chunks()
    with pa.ipc.new_stream(sink, bare.schema) as writer:
        writer.write_table(bare)
    h.update(sink.getvalue())
    h.update(json.dumps({"units": units, "metadata": metadata}, sort_keys=True, default=str).encode())
    return h.hexdigest()[:HASH_CHARS]


def version_of(df: pd.DataFrame, *, units: dict | None = None, metadata: dict | None = None) -> str:
    """The version :func:`write` would give this table (to place files beside it in advance)."""
    table = _to_table(df)
    all_units = {**column_units(df.columns), **(units or {})}
    return _content_hash(table, all_units, _jsonable(metadata or {}))


def _jsonable(obj):
    return json.loads(json.dumps(obj, sort_keys=True, default=str))


# --------------------------------------------------------------------------- atomic files


def _fsync_dir(directory: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(directory, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _tmp_name(final: Path) -> Path:
    return final.with_name(f".{final.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")


@contextlib.contextmanager
def _locked(store: Path):
    store.mkdir(parents=True, exist_ok=True)
    with open(store / LOCK, "a+b") as fh:
        fcntl.flock(fh.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh.fileno(), fcntl.LOCK_UN)


def _publish(tmp: Path, final: Path) -> bool:
    """Rename tmp onto final unless final exists (caller holds the lock). True if published."""
    if final.exists():
        tmp.unlink(missing_ok=True)
        return False
    os.replace(tmp, final)
    _fsync_dir(final.parent)
    return True


def _write_tmp(final: Path, write) -> Path:
    """Temporary file beside ``final`` filled by ``write(fh)``, flushed and fsynced."""
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = _tmp_name(final)
    with open(tmp, "wb") as fh:
        write(fh)
        fh.flush()
        os.fsync(fh.fileno())
    return tmp


def _write_bytes_tmp(final: Path, data: bytes) -> Path:
    return _write_tmp(final, lambda fh: fh.write(data))


def _write_parquet_tmp(final: Path, table: pa.Table) -> Path:
    return _write_tmp(final, lambda fh: pq.write_table(table, fh))


# --------------------------------------------------------------------------- manifest


def _empty_manifest() -> pd.DataFrame:
    return pd.DataFrame({
        "asset": pd.Series(dtype="object"), "experiment": pd.Series(dtype="object"),
        "version": pd.Series(dtype="object"),
        "code_version": pd.Series(dtype="object"), "inputs": pd.Series(dtype="object"),
        "run_id": pd.Series(dtype="object"), "created_utc": pd.Series(dtype="object"),
        "rows": pd.Series(dtype="int64"), "path": pd.Series(dtype="object"),
        "reused": pd.Series(dtype="bool"),
    })


def _read_manifest(store: Path) -> pd.DataFrame:
    p = store / MANIFEST
    if not p.exists():
        return _empty_manifest()
    df = pq.read_table(p).to_pandas()
    if "experiment" not in df:        # a manifest written before experiments had folders
        df.insert(1, "experiment", "")
    return df


def _append_manifest(store: Path, row: dict) -> None:
    """Append one row: read, extend, write to a temp file, fsync, rename (lock held)."""
    old = _read_manifest(store)
    new = pd.concat([old, pd.DataFrame([row], columns=MANIFEST_COLUMNS)], ignore_index=True)
    new = new.astype({"rows": "int64", "reused": "bool"})
    table = pa.Table.from_pandas(new[MANIFEST_COLUMNS], preserve_index=False)
    final = store / MANIFEST
    tmp = _write_parquet_tmp(final, table)
    os.replace(tmp, final)
    _fsync_dir(store)


def manifest(*, store_root=None, absolute: bool = True) -> pd.DataFrame:
    """Every write, oldest first. ``path`` is absolute unless ``absolute=False`` (then relative
    to the store root, as stored). ``inputs`` is a JSON object of input versions."""
    store = root(store_root)
    df = _read_manifest(store)
    if absolute and len(df):
        df["path"] = [str(store / p) for p in df["path"]]
    return df


def _rows(store: Path, asset: str, experiment: str | None) -> pd.DataFrame:
    df = _read_manifest(store)
    df = df[df["asset"] == asset]
    if experiment is not None:
        df = df[df["experiment"] == experiment]
    return df.reset_index(drop=True)


def versions(asset: str, *, experiment: str | None = None, store_root=None) -> pd.DataFrame:
    """Manifest rows of one asset, oldest first: of one experiment, or of all (``None``)."""
    _check_asset(asset)
    exp = None if experiment is None else _check_experiment(experiment)
    df = manifest(store_root=store_root)
    df = df[df["asset"] == asset]
    if exp is not None:
        df = df[df["experiment"] == exp]
    return df.reset_index(drop=True)


def experiments(asset: str | None = None, *, store_root=None) -> list[str]:
    """The experiments the store holds artefacts of (of one asset, when given), sorted."""
    df = _read_manifest(root(store_root))
    if asset is not None:
        df = df[df["asset"] == _check_asset(asset)]
    return sorted(e for e in set(df["experiment"]) if e)


def _only_experiment(store: Path, asset: str) -> str:
    """The one experiment holding ``asset`` ('' when none does); an error naming them when several do."""
    names = experiments(asset, store_root=store)
    if len(names) > 1:
        raise StoreError(f"store: {asset} is held for {len(names)} experiments ({', '.join(names)}): "
                         "pass experiment=NAME")
    return names[0] if names else ""


def latest(asset: str, *, experiment: str | None = None, store_root=None) -> str:
    """Version of the most recent write of an asset, for one experiment.

    Without ``experiment``: the one experiment that holds the asset; an error naming them when
    several do (pass ``experiment=``); the asset's writes of no experiment when none does.
    """
    _check_asset(asset)
    store = root(store_root)
    experiment = _only_experiment(store, asset) if experiment is None else _check_experiment(experiment)
    rows = _rows(store, asset, experiment)
    if rows.empty:
        where = f" of experiment {experiment!r}" if experiment else ""
        raise StoreError(f"store: no versions of asset {asset!r}{where} under {store}")
    return str(rows["version"].iloc[-1])


def lineage(asset: str, version: str = "latest", *, experiment: str | None = None, store_root=None) -> pd.DataFrame:
    """Every stored version a version was made from, transitively (the manifest's ``inputs``).

    Columns: asset, experiment, version, via (the asset whose input it is), depth (1 = a direct
    input); one row per input of each version met (a version read by two assets is listed twice,
    its inputs once). An input ``name`` is of the same experiment; ``name@experiment`` of another
    one. Each version's inputs are those of its most recent write.
    """
    store = root(store_root)
    if version == "latest":
        version = latest(asset, experiment=experiment, store_root=store)
    if experiment is None:
        rows = _rows(store, asset, None)
        hit = rows[rows["version"] == version]
        experiment = str(hit["experiment"].iloc[-1]) if len(hit) else ""
    df = _read_manifest(store)
    recorded = {(a, e, v): i for a, e, v, i in zip(df["asset"], df["experiment"], df["version"], df["inputs"])}
    out, seen = [], set()
    todo = [(asset, experiment, version, 0)]
    while todo:
        a, e, v, depth = todo.pop(0)
        for name, ver in json.loads(recorded.get((a, e, v)) or "{}").items():
            dep, _, dep_exp = name.partition("@")
            node = (dep, dep_exp if dep_exp else e, str(ver))
            out.append({"asset": node[0], "experiment": node[1], "version": node[2], "via": a, "depth": depth + 1})
            if node not in seen:
                seen.add(node)
                todo.append((*node, depth + 1))
    return pd.DataFrame(out, columns=["asset", "experiment", "version", "via", "depth"])


# --------------------------------------------------------------------------- write / read


def write(
    asset: str,
    df: pd.DataFrame,
    *,
    experiment: str | None = None,
    inputs: dict[str, str] | None = None,
    code_version: str | None = None,
    run_id: str | None = None,
    metadata: dict | None = None,
    units: dict[str, str] | None = None,
    store_root=None,
) -> WriteResult:
    """Store a table as ``[experiments/<experiment>/]<asset>/<hash>.parquet``; identical content
    reuses the existing file.

    ``inputs``: versions of the inputs it was made from ({asset: version} of the same experiment,
    ``asset@experiment`` for another one's); ``units`` adds to or
    overrides the units derived from the column suffixes; ``metadata`` (JSON-able) is stored in
    the file and is part of the content hash.
    """
    _check_asset(asset)
    experiment = _check_experiment(experiment)
    store = root(store_root)
    table = _to_table(df)
    all_units = {**column_units(df.columns), **(units or {})}
    meta = _jsonable(metadata or {})
    version = _content_hash(table, all_units, meta)
    inputs = {str(k): str(v) for k, v in (inputs or {}).items()}
    created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="microseconds")
    info = {
        "asset": asset, "experiment": experiment, "version": version, "code_version": code_version, "inputs": inputs,
        "run_id": run_id, "created_utc": created, "rows": len(df), "units": all_units,
        "metadata": meta,
    }
    final = _asset_dir(store, asset, experiment) / f"{version}.parquet"
    tmp = None
    if not final.exists():
        schema_meta = dict(table.schema.metadata or {})
        schema_meta[META_KEY] = json.dumps(info, sort_keys=True).encode()
        table = table.replace_schema_metadata(schema_meta)
        tmp = _write_parquet_tmp(final, table)
    with _locked(store):
        published = _publish(tmp, final) if tmp is not None else False
        _append_manifest(store, {
            "asset": asset, "experiment": experiment, "version": version, "code_version": code_version,
            "inputs": json.dumps(inputs, sort_keys=True), "run_id": run_id,
            "created_utc": created, "rows": len(df),
            "path": final.relative_to(store).as_posix(), "reused": not published,
        })
    return WriteResult(asset, version, final, len(df), not published)


def load(asset: str, version: str = "latest", *, experiment: str | None = None, columns=None,
         store_root=None) -> pd.DataFrame:
    """Read one version of an asset (default: the latest of the experiment) as a DataFrame.
    Without ``experiment`` it is an error when several experiments hold the asset."""
    return pd.read_parquet(path(asset, version, experiment=experiment, store_root=store_root), columns=columns)


def read_info(asset: str, version: str = "latest", *, experiment: str | None = None, store_root=None) -> dict:
    """The ``gearcore`` schema metadata of a stored version (units, provenance, metadata)."""
    schema = pq.read_schema(path(asset, version, experiment=experiment, store_root=store_root))
    raw = (schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise StoreError(f"store: {asset}@{version} has no gearcore metadata")
    return json.loads(raw)


def units_of(asset: str, version: str = "latest", *, experiment: str | None = None, store_root=None) -> dict[str, str]:
    return read_info(asset, version, experiment=experiment, store_root=store_root)["units"]


# --------------------------------------------------------------------------- files beside


def write_file(asset: str, version: str, name: str, data, *, experiment: str | None = None,
               store_root=None) -> FileResult:
    """Store a file beside a version: ``[experiments/<experiment>/]<asset>/<version>/<name>``, immutable.

    ``data``: bytes or a path to copy. The same bytes again reuse the file; different bytes
    under an existing name are stored as ``<stem>.<hash8><suffix>`` instead (never overwritten).
    """
    if not _FILE.match(name):
        raise StoreError(f"store: bad file name {name!r}")
    if not isinstance(data, (bytes, bytearray, memoryview)):
        data = Path(data).read_bytes()
    data = bytes(data)
    store = root(store_root)
    _check_asset(asset)
    final = _asset_dir(store, asset, _check_experiment(experiment)) / version / name
    if final.exists():
        if final.read_bytes() == data:
            return FileResult(final, True)
        digest = hashlib.sha256(data).hexdigest()[:8]
        final = final.with_name(f"{final.stem}.{digest}{final.suffix}")
        if final.exists():
            return FileResult(final, True)
    tmp = _write_bytes_tmp(final, data)
    with _locked(store):
        published = _publish(tmp, final)
    return FileResult(final, not published)


def write_figure(asset: str, version: str, name: str, fig, *, experiment: str | None = None,
                 store_root=None) -> FileResult:
    """Save a matplotlib figure as PNG (gear_core.plotting.png_bytes) beside a version (``name``
    with or without ``.png``); the figure is closed."""
    from .plotting import png_bytes

    if not name.endswith(".png"):
        name += ".png"
    return write_file(asset, version, name, png_bytes(fig), experiment=experiment, store_root=store_root)
