"""Report asset (group "report"): the HTML report and the table side by side with the paper.

report   reads the latest materialised version of each summary asset (ltca, optimum_design,
         dynamic_summary, rig_rms, test_vs_simulation, pareto_front, rig_speed_frequency_map)
         and the figures stored beside every upstream asset, writes ``report.html`` and its
         PNGs beside its own Parquet in the store (path in the metadata, and logged), and
         returns the paper comparison (gear_core.report.paper_comparison) as its table. The
         upstream assets are plain deps, read through the store, so a part that has not been
         computed shows "not computed" instead of failing the report.
"""

import math
import tempfile
from pathlib import Path

import dagster as dg
import pandas as pd

from gear_core import report as R
from gear_core import store as gear_store

from ..io_manager import versioned
from ..resources import ExperimentResource, StoreResource

GROUP = "report"
CODE_VERSION = "report-1"
UPSTREAM = ("experiment", "tooth_geometry", "tca", "ltca", "ltca_lte", "objective_grid",
            "optimization_study", "pareto_front", "optimum_design", "dynamic_summary", "rig_rms",
            "rig_speed_frequency_map", "test_vs_simulation")


def _version(context, asset: str, root) -> str | None:
    """The version recorded by the asset's latest materialisation, else the store's latest."""
    try:
        event = context.instance.get_latest_materialization_event(dg.AssetKey(asset))
    except Exception:   # noqa: BLE001 - direct invocation without an instance
        event = None
    if event is not None and event.asset_materialization is not None:
        value = event.asset_materialization.metadata.get("version")
        if value is not None and (root / asset / f"{value.value}.parquet").exists():
            return str(value.value)
    try:
        return gear_store.latest(asset, store_root=root)
    except gear_store.StoreError:
        return None


def comparison_metadata(cmp: pd.DataFrame) -> dict:
    """Numeric metadata per comparison row: paper/<key>/<design>/<condition>/{ours,difference_percent}."""
    meta = {}
    for r in cmp.itertuples(index=False):
        elastic = "_elastic" if "elastic" in r.quantity else ""
        base = f"paper/{r.key}{elastic}/{r.design}/{r.condition}"
        for name in ("ours", "difference_percent"):
            v = float(getattr(r, name))
            if math.isfinite(v):
                meta[f"{base}/{name}"] = v
    return meta


@dg.asset(
    group_name=GROUP, code_version=CODE_VERSION, kinds={"pandas", "parquet", "html"},
    deps=[dg.AssetKey(a) for a in UPSTREAM],
    automation_condition=dg.AutomationCondition.eager(),
    description="report.html (geometry, designs, TE, stiffness, pressure, optimisation landscape and "
                "Pareto front, RMS curves, rig figures) beside the Parquet in the store; the table is "
                "our numbers side by side with the paper's Tables 3 to 6, natural frequencies and "
                "the test-rig peaks (ours, paper, difference, unit, source).",
)
def report(context: dg.AssetExecutionContext, experiment_file: ExperimentResource,
           store: StoreResource) -> dg.Output:
    exp = experiment_file.load()
    root = store.path()
    versions = {a: _version(context, a, root) for a in UPSTREAM}
    missing = sorted(a for a, v in versions.items() if v is None)
    with tempfile.TemporaryDirectory() as tmp:
        res = R.build(Path(tmp) / "report", exp, versions, store_root=root)
        cmp = res.tables["paper_comparison"].reset_index(drop=True)
        version = gear_store.version_of(cmp)
        page = None
        for f in sorted(res.path.parent.iterdir()):
            written = store.write_file("report", version, f.name, f.read_bytes())
            if f.name == R.REPORT_NAME:
                page = written.path
    context.log.info(f"report: {page}")
    if missing:
        context.log.warning(f"report: not computed (no stored version): {', '.join(missing)}")
    meta = {
        "report_html": dg.MetadataValue.path(str(page)),
        "figures": len(res.figures),
        "not_computed": dg.MetadataValue.json(missing),
        "input_versions": dg.MetadataValue.json({a: v for a, v in versions.items() if v}),
        **comparison_metadata(cmp),
    }
    return versioned(cmp, meta)
