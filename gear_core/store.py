"""Versioned, content-addressed Parquet store (DESIGN.md section 7).

Layout under the store root (env ``GEARCORE_STORE``, default ``<project>/data/store``)::

    <root>/manifest.parquet                 one row per write (append-only log)
    <root>/.manifest.lock                   fcntl lock serialising manifest updates
    <root>/<asset>/<version>.parquet        immutable artefact, version = content hash
    <root>/<asset>/<version>/<name>         files beside it (figure PNGs, STL meshes ...)

The version is the first 16 hex digits of a SHA-256 over the table's data (Arrow IPC stream of
the table without the pandas metadata), its column units and the caller's ``metadata``.
Provenance (code version, input versions, run id, time) is recorded in the manifest and in the
file's schema metadata, but is not part of the hash: writing the same content again, from any
code version, returns the same version, does not touch the file, and appends one manifest row
(``reused = True``), so the manifest is the full history and ``latest`` is the most recent write.

Files are written to a temporary name in the same directory, fsynced and renamed with
``os.replace`` while the store lock is held, so readers never see a partial file and an existing
version is never overwritten. Nothing is ever deleted.

Schema metadata key ``b"gearcore"`` holds JSON: asset, version, code_version, inputs, run_id,
created_utc, units (column -> unit, derived from the column suffix, see :data:`SUFFIX_UNITS`)
and metadata.

pandas users::

    from gear_core import store
    df = store.load("ltca")                  # latest version
    store.manifest()                         # every write, with absolute paths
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

__all__ = [
    "StoreError", "WriteResult", "FileResult", "root", "write", "load", "latest", "path",
    "manifest", "versions", "read_info", "units_of", "column_units", "version_of",
    "write_file", "write_figure", "files_dir",
]

META_KEY = b"gearcore"
MANIFEST = "manifest.parquet"
LOCK = ".manifest.lock"
HASH_CHARS = 16
MANIFEST_COLUMNS = ["asset", "version", "code_version", "inputs", "run_id", "created_utc",
                    "rows", "path", "reused"]

#: Column-name suffix -> unit. Longest suffix wins (``_n_per_m`` before ``_m``).
SUFFIX_UNITS: dict[str, str] = {
    "_n_per_m": "N/m", "_n_per_um": "N/um", "_n_per_mm": "N/mm", "_kg_m3": "kg/m^3",
    "_kgm2": "kg m^2", "_mps2": "m/s^2", "_mps": "m/s", "_nmm": "N mm", "_nm": "N m",
    "_um": "um", "_mm": "mm", "_m": "m", "_n": "N", "_kn": "kN", "_pa": "Pa", "_mpa": "MPa",
    "_gpa": "GPa", "_hz": "Hz", "_rpm": "rpm", "_rad": "rad", "_deg": "deg", "_s": "s",
    "_ms": "ms", "_kg": "kg", "_g": "g", "_pct": "%", "_percent": "%", "_w": "W", "_j": "J",
}
_SUFFIXES = sorted(SUFFIX_UNITS, key=len, reverse=True)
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
    if asset == MANIFEST.removesuffix(".parquet"):
        raise StoreError(f"store: {asset!r} is reserved")
    return asset


def path(asset: str, version: str = "latest", *, store_root=None) -> Path:
    """Absolute path of one version of an asset (``latest`` resolved through the manifest)."""
    _check_asset(asset)
    if version == "latest":
        version = latest(asset, store_root=store_root)
    p = root(store_root) / asset / f"{version}.parquet"
    if not p.exists():
        raise StoreError(f"store: {asset} has no version {version!r} ({p} does not exist)")
    return p


def files_dir(asset: str, version: str, *, store_root=None) -> Path:
    """Folder beside a version for its figures and binary files (not created)."""
    _check_asset(asset)
    return root(store_root) / asset / version


# --------------------------------------------------------------------------- units & hashing


def column_units(columns) -> dict[str, str]:
    """Units of the columns whose name ends with a known suffix (``pplte_um`` -> ``um``)."""
    out = {}
    for col in columns:
        name = str(col).lower()
        for suffix in _SUFFIXES:
            if name.endswith(suffix) and len(name) > len(suffix):
                out[str(col)] = SUFFIX_UNITS[suffix]
                break
    return out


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
        "asset": pd.Series(dtype="object"), "version": pd.Series(dtype="object"),
        "code_version": pd.Series(dtype="object"), "inputs": pd.Series(dtype="object"),
        "run_id": pd.Series(dtype="object"), "created_utc": pd.Series(dtype="object"),
        "rows": pd.Series(dtype="int64"), "path": pd.Series(dtype="object"),
        "reused": pd.Series(dtype="bool"),
    })


def _read_manifest(store: Path) -> pd.DataFrame:
    p = store / MANIFEST
    if not p.exists():
        return _empty_manifest()
    return pq.read_table(p).to_pandas()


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


def versions(asset: str, *, store_root=None) -> pd.DataFrame:
    """Manifest rows of one asset, oldest first."""
    df = manifest(store_root=store_root)
    return df[df["asset"] == _check_asset(asset)].reset_index(drop=True)


def latest(asset: str, *, store_root=None) -> str:
    """Version of the most recent write of an asset."""
    rows = versions(asset, store_root=store_root)
    if rows.empty:
        raise StoreError(f"store: no versions of asset {asset!r} under {root(store_root)}")
    return str(rows["version"].iloc[-1])


# --------------------------------------------------------------------------- write / read


def write(
    asset: str,
    df: pd.DataFrame,
    *,
    inputs: dict[str, str] | None = None,
    code_version: str | None = None,
    run_id: str | None = None,
    metadata: dict | None = None,
    units: dict[str, str] | None = None,
    store_root=None,
) -> WriteResult:
    """Store a table as ``<asset>/<hash>.parquet``; identical content reuses the existing file.

    ``inputs``: versions of the inputs it was made from ({asset: version}); ``units`` adds to or
    overrides the units derived from the column suffixes; ``metadata`` (JSON-able) is stored in
    the file and is part of the content hash.
    """
    _check_asset(asset)
    store = root(store_root)
    table = _to_table(df)
    all_units = {**column_units(df.columns), **(units or {})}
    meta = _jsonable(metadata or {})
    version = _content_hash(table, all_units, meta)
    inputs = {str(k): str(v) for k, v in (inputs or {}).items()}
    created = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="microseconds")
    info = {
        "asset": asset, "version": version, "code_version": code_version, "inputs": inputs,
        "run_id": run_id, "created_utc": created, "rows": len(df), "units": all_units,
        "metadata": meta,
    }
    final = store / asset / f"{version}.parquet"
    tmp = None
    if not final.exists():
        schema_meta = dict(table.schema.metadata or {})
        schema_meta[META_KEY] = json.dumps(info, sort_keys=True).encode()
        table = table.replace_schema_metadata(schema_meta)
        tmp = _write_parquet_tmp(final, table)
    with _locked(store):
        published = _publish(tmp, final) if tmp is not None else False
        _append_manifest(store, {
            "asset": asset, "version": version, "code_version": code_version,
            "inputs": json.dumps(inputs, sort_keys=True), "run_id": run_id,
            "created_utc": created, "rows": len(df),
            "path": final.relative_to(store).as_posix(), "reused": not published,
        })
    return WriteResult(asset, version, final, len(df), not published)


def load(asset: str, version: str = "latest", *, columns=None, store_root=None) -> pd.DataFrame:
    """Read one version of an asset (default the latest) as a DataFrame."""
    return pd.read_parquet(path(asset, version, store_root=store_root), columns=columns)


def read_info(asset: str, version: str = "latest", *, store_root=None) -> dict:
    """The ``gearcore`` schema metadata of a stored version (units, provenance, metadata)."""
    schema = pq.read_schema(path(asset, version, store_root=store_root))
    raw = (schema.metadata or {}).get(META_KEY)
    if raw is None:
        raise StoreError(f"store: {asset}@{version} has no gearcore metadata")
    return json.loads(raw)


def units_of(asset: str, version: str = "latest", *, store_root=None) -> dict[str, str]:
    return read_info(asset, version, store_root=store_root)["units"]


# --------------------------------------------------------------------------- files beside


def write_file(asset: str, version: str, name: str, data, *, store_root=None) -> FileResult:
    """Store a file beside a version: ``<asset>/<version>/<name>``, immutable.

    ``data``: bytes or a path to copy. The same bytes again reuse the file; different bytes
    under an existing name are stored as ``<stem>.<hash8><suffix>`` instead (never overwritten).
    """
    if not _FILE.match(name):
        raise StoreError(f"store: bad file name {name!r}")
    if not isinstance(data, (bytes, bytearray, memoryview)):
        data = Path(data).read_bytes()
    data = bytes(data)
    store = root(store_root)
    final = files_dir(asset, version, store_root=store) / name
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


def write_figure(asset: str, version: str, name: str, fig, *, dpi: int = 120, store_root=None) -> FileResult:
    """Save a matplotlib figure as PNG beside a version (``name`` with or without ``.png``)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, metadata={"Software": None})
    if not name.endswith(".png"):
        name += ".png"
    return write_file(asset, version, name, buf.getvalue(), store_root=store_root)
