"""Observed sources: the experiment file and the test-rig campaign folder.

Both are observable source assets (group "sources") whose data version is a SHA-256 of their
content, so Dagster marks the assets computed from them stale when, and only when, the content
changes (touching a file or re-observing an unchanged folder changes nothing):

experiment_toml  sha256 of the experiment file's bytes (the file of the ``experiment_file``
                 resource, env ``GEARCORE_EXPERIMENT``). ``experiment`` depends on it.
rig_folder       sha256 over the sorted relative names, sizes and content hashes of every file
                 of the experiment's ``[rig] folder`` (runs.csv, the recordings, rejected/ and its
                 notes; hidden files skipped). ``rig_recordings`` depends on it. The content is
                 hashed in full (about 1 GB/s; the paper's virtual campaign is a few hundred MB);
                 per-file hashes are memoised on (path, size, mtime_ns) in the process, so the
                 long-running code server re-reads only files whose size or mtime changed.
                 A missing folder has the data version ``missing``.

``observe_sources`` (job) observes both; ``observe_sources_schedule`` runs it every 10 minutes
(RUNNING by default, needs the daemon: ``make ui`` starts it). ``python -m pipelines.run`` (make
run) observes them in-process before deciding what is stale.
"""

from __future__ import annotations

import hashlib
import threading
import warnings
from pathlib import Path

import dagster as dg

from .resources import ExperimentResource, project_path

GROUP = "sources"
EXPERIMENT_SOURCE = dg.AssetKey("experiment_toml")
RIG_SOURCE = dg.AssetKey("rig_folder")
OBSERVE_CRON = "*/10 * * * *"
MISSING = "missing"
_CHUNK = 1 << 20

_memo: dict[tuple[str, int, int], str] = {}
_memo_lock = threading.Lock()


def file_sha256(path: Path) -> str:
    """SHA-256 of a file's bytes (memoised on path, size and mtime_ns)."""
    st = path.stat()
    key = (str(path), st.st_size, st.st_mtime_ns)
    with _memo_lock:
        if key in _memo:
            return _memo[key]
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            h.update(chunk)
    digest = h.hexdigest()
    with _memo_lock:
        _memo[key] = digest
    return digest


def folder_files(folder: Path) -> list[Path]:
    """Every non-hidden file under ``folder``, sorted by relative POSIX path."""
    if not folder.is_dir():
        return []
    files = [p for p in folder.rglob("*")
             if p.is_file() and not any(part.startswith(".") for part in p.relative_to(folder).parts)]
    return sorted(files, key=lambda p: p.relative_to(folder).as_posix())


def folder_fingerprint(folder: Path) -> tuple[str, int, int]:
    """(sha256 over name, size and content hash of every file, number of files, total bytes);
    the version is ``missing`` when the folder does not exist."""
    folder = Path(folder)
    if not folder.is_dir():
        return MISSING, 0, 0
    h = hashlib.sha256()
    n = total = 0
    for p in folder_files(folder):
        size = p.stat().st_size
        h.update(f"{p.relative_to(folder).as_posix()}\0{size}\0{file_sha256(p)}\n".encode())
        n += 1
        total += size
    return h.hexdigest(), n, total


def experiment_fingerprint(path: Path) -> str:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: experiment file not found (GEARCORE_EXPERIMENT / experiment_file.path)")
    return hashlib.sha256(path.read_bytes()).hexdigest()


# observable_source_asset is marked beta in Dagster 1.13; the API used here is the documented one
warnings.filterwarnings("ignore", message=".*observable_source_asset.*", category=dg.BetaWarning)


@dg.observable_source_asset(
    key=EXPERIMENT_SOURCE, group_name=GROUP,
    description="The experiment TOML file; data version = sha256 of its bytes.",
)
def experiment_toml(context, experiment_file: ExperimentResource) -> dg.ObserveResult:
    path = experiment_file.file()
    digest = experiment_fingerprint(path)
    return dg.ObserveResult(data_version=dg.DataVersion(digest), metadata={
        "path": dg.MetadataValue.path(str(path)), "sha256": digest, "bytes": path.stat().st_size})


def rig_folder_of(experiment_file: ExperimentResource) -> Path:
    """The experiment's [rig] folder (relative to the project root)."""
    return project_path(experiment_file.load().rig.folder)


@dg.observable_source_asset(
    key=RIG_SOURCE, group_name=GROUP,
    description="The test-rig campaign folder of the experiment ([rig] folder); data version = "
                "sha256 over file names, sizes and content hashes (runs.csv, recordings, rejected/).",
)
def rig_folder(context, experiment_file: ExperimentResource) -> dg.ObserveResult:
    folder = rig_folder_of(experiment_file)
    digest, n, total = folder_fingerprint(folder)
    return dg.ObserveResult(data_version=dg.DataVersion(digest), metadata={
        "folder": dg.MetadataValue.path(str(folder)), "files": n, "bytes": total,
        "has_runs_csv": (folder / "runs.csv").is_file()})


SOURCE_ASSETS = [experiment_toml, rig_folder]

observe_sources_job = dg.define_asset_job(
    "observe_sources", selection=dg.AssetSelection.assets(EXPERIMENT_SOURCE, RIG_SOURCE),
    description="Observe the experiment file and the rig folder (data version = content hash).",
)

observe_sources_schedule = dg.ScheduleDefinition(
    name="observe_sources_schedule", job=observe_sources_job, cron_schedule=OBSERVE_CRON,
    default_status=dg.DefaultScheduleStatus.RUNNING,
    description="Every 10 minutes: observe the sources, so the eager assets downstream of a changed "
                "experiment file or rig folder are requested by the automation sensor.",
)
