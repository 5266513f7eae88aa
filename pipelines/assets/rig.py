"""Test-rig assets (group "rig"): thin wrappers around gear_core.rig.

rig_recordings           one dynamic partition (``rig_recordings``) per recording file of the
                         campaign folder; imports and validates it (a rejected file is moved to
                         rejected/ with its note and gives an empty table with the reason in the
                         metadata); samples in m/s^2, units and provenance in metadata.
rig_rms                  RMS of the filtered acceleration per recording and channel (all partitions).
rig_speed_frequency_map  Welch PSD per recording and channel (paper Figure 16) plus, as metadata,
                         the detected fixed-frequency rig resonance bands.
test_vs_simulation       normalised test and simulation curves per design (paper Figure 17), from
                         rig_rms and the dynamics helper's ``dynamic_response``; metrics as metadata.

``rig_recordings_sensor`` adds a partition (and a run request) for each new recording listed in
runs.csv; it must be added to the Definitions' sensors (``sensors`` below).
"""
from __future__ import annotations

import os
from pathlib import Path

import dagster as dg
import pandas as pd

from gear_core import rig as R

GROUP = "rig"
CODE_VERSION = "rig-1"
rig_partitions = dg.DynamicPartitionsDefinition(name="rig_recordings")


class RigConfig(dg.Config):
    """Experiment file (settings, pinion teeth, sweep, designs) and campaign folder
    (empty: the experiment's [rig] folder)."""

    experiment: str = os.environ.get("GEARCORE_EXPERIMENT", "experiments/paper_2022/gear_set.toml")
    folder: str = ""
    condition: str = "ideal"


def _setup(config: RigConfig):
    from gear_core.config import load_experiment

    exp = load_experiment(config.experiment)
    folder = Path(config.folder or exp.rig.folder)
    return exp, folder, R.RigSettings.from_experiment(exp)


def _md_table(df: pd.DataFrame) -> dg.MetadataValue:
    if df is None or len(df) == 0:
        return dg.MetadataValue.md("(none)")
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for r in df.itertuples(index=False):
        lines.append("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in r) + " |")
    return dg.MetadataValue.md("\n".join(lines))


@dg.asset(group_name=GROUP, partitions_def=rig_partitions, io_manager_key="io_manager", code_version=CODE_VERSION,
          description="One imported test-rig recording (m/s^2), validated; empty if rejected.")
def rig_recordings(context: dg.AssetExecutionContext, config: RigConfig) -> pd.DataFrame:
    _, folder, settings = _setup(config)
    recs, rejection = R.import_recording(folder, context.partition_key, settings)
    df = R.recording_to_frame(recs)
    meta = {"file": context.partition_key, "rows": len(df), "segments": len(recs),
            "rejected": rejection is not None, "units": df.attrs.get("units", {})}
    if rejection is not None:
        context.log.warning(f"rejected {rejection.file}: {rejection.error}")
        meta["error"] = rejection.error
    else:
        meta.update({"design": recs[0].design, "speed_rpm": recs[0].speed_rpm,
                     "sample_rate_hz": recs[0].sample_rate_hz, "sha256": recs[0].source_sha256,
                     "synthetic": recs[0].synthetic})
    context.add_output_metadata(meta)
    return df


def _process(rig_recordings: dict, settings: R.RigSettings) -> R.CampaignResult:
    def items():
        for key in sorted(rig_recordings):
            yield from R.recording_from_frame(rig_recordings[key])
    return R.process_recordings(items(), settings)


_all = dg.AssetIn("rig_recordings", partition_mapping=dg.AllPartitionMapping())


@dg.asset(group_name=GROUP, ins={"rig_recordings": _all}, io_manager_key="io_manager", code_version=CODE_VERSION,
          description="RMS of the band-passed acceleration per design, speed and channel (paper Figure 15).")
def rig_rms(context: dg.AssetExecutionContext, config: RigConfig, rig_recordings: dict) -> pd.DataFrame:
    _, _, settings = _setup(config)
    res = _process(rig_recordings, settings)
    context.add_output_metadata({"recordings": int(res.rms[["file", "segment"]].drop_duplicates().shape[0]),
                                 "peaks": _md_table(res.peaks()), "filter": settings.filter,
                                 "band_hz": list(settings.band_hz)})
    return res.rms


@dg.asset(group_name=GROUP, ins={"rig_recordings": _all}, io_manager_key="io_manager", code_version=CODE_VERSION,
          description="Power spectral density per speed step and channel (paper Figure 16).")
def rig_speed_frequency_map(context: dg.AssetExecutionContext, config: RigConfig, rig_recordings: dict) -> pd.DataFrame:
    _, _, settings = _setup(config)
    res = _process(rig_recordings, settings)
    context.add_output_metadata({"resonance_bands": _md_table(res.resonance_bands),
                                 "resolution_hz": settings.resolution_hz})
    return res.speed_frequency_map


@dg.asset(group_name=GROUP, ins={"rig_rms": dg.AssetIn("rig_rms"), "dynamic_response": dg.AssetIn("dynamic_response")},
          io_manager_key="io_manager", code_version=CODE_VERSION,
          description="Normalised RMS of test and simulation per design (paper Figure 17).")
def test_vs_simulation(context: dg.AssetExecutionContext, config: RigConfig, rig_rms: pd.DataFrame,
                       dynamic_response: pd.DataFrame) -> pd.DataFrame:
    _, _, settings = _setup(config)
    sim = dynamic_response
    if "direction" in sim.columns:
        sim = sim[sim["direction"] == "up"]
    curves, metrics = R.compare_with_simulation(rig_rms, sim, condition=config.condition,
                                                normalise=settings.normalise,
                                                reference_speed_rpm=settings.reference_speed_rpm)
    context.add_output_metadata({"metrics": _md_table(metrics)})
    return curves


@dg.sensor(name="rig_recordings_sensor", minimum_interval_seconds=60, default_status=dg.DefaultSensorStatus.STOPPED,
           asset_selection=[rig_recordings])
def rig_recordings_sensor(context: dg.SensorEvaluationContext):
    """New recordings listed in runs.csv become partitions of rig_recordings, with a run each."""
    from gear_core.config import load_experiment

    exp = load_experiment(os.environ.get("GEARCORE_EXPERIMENT", "experiments/paper_2022/gear_set.toml"))
    folder = Path(exp.rig.folder)
    if not (folder / R.recordings.MANIFEST).is_file():
        return dg.SkipReason(f"{folder}: no runs.csv")
    keys = R.list_recordings(folder, R.RigSettings.from_experiment(exp))
    have = set(context.instance.get_dynamic_partitions(rig_partitions.name))
    new = [k for k in keys if k not in have]
    if not new:
        return dg.SkipReason("no new recordings")
    return dg.SensorResult(run_requests=[dg.RunRequest(partition_key=k) for k in new],
                           dynamic_partitions_requests=[rig_partitions.build_add_request(new)])


assets = [rig_recordings, rig_rms, rig_speed_frequency_map, test_vs_simulation]
sensors = [rig_recordings_sensor]
