"""The analyses over load, tolerances and modes as assets of the shared chain (tests/pipeline_chain.py):
the load sweep and the Harris map agree with the single LTCA at the design torque, the Monte Carlo
tables agree with their samples (and with the nominal LTCA when every tolerance has zero width),
the modes agree with the dynamic sweep's natural frequency, and the robust optimum is analysed
beside the optimum wherever the robust study produced one."""

import dagster as dg
import numpy as np
import pandas as pd
import pytest

from gear_core import store
from gear_core.optimize import design_from_table
from pipelines.metadata import latest_materialization

DESIGN_TORQUE_NMM = 329.35      # the paper's, one of the chain's sweep torques
CONDITIONS = {"ideal", "horizontal", "vertical"}
#: the designs every stage after the optimisation analyses: the paper case has [tolerances], so a
#: robust optimum; the variant's tolerances are of zero width, so none
ANALYSED = {"paper": {"original", "optimum", "robust_optimum"}, "variant": {"original", "optimum"}}


def _load(chain, asset, name="paper") -> pd.DataFrame:
    return store.load(asset, experiment=name, store_root=chain.store)


def _ltca(chain, name="paper") -> pd.DataFrame:
    return pd.concat([_load(chain, "ltca", name), _load(chain, "optimum_ltca", name)], ignore_index=True)


def _metadata(chain, asset, name="paper") -> dict:
    with chain.instance() as instance:
        return latest_materialization(instance, dg.AssetKey(asset), name).metadata


def _has_inline_png(meta: dict, figure: str) -> bool:
    return f"figure/{figure}" in meta and "data:image/png;base64," in meta["figures"].value


def test_load_sweep_of_every_design_equals_the_ltca_at_the_design_torque(chain):
    sweep = _load(chain, "load_sweep")
    assert set(sweep["design"]) == ANALYSED["paper"] and set(sweep["condition"]) == CONDITIONS
    assert sorted(set(sweep["torque_nmm"])) == [100.0, DESIGN_TORQUE_NMM, 800.0] and len(sweep) == 3 * 3 * 3
    at = sweep[sweep["torque_nmm"] == DESIGN_TORQUE_NMM].merge(_ltca(chain), on=["design", "condition"],
                                                              suffixes=("", "_ltca"))
    assert len(at) == 9
    np.testing.assert_allclose(at["pplte_um"], at["pplte_um_ltca"], rtol=1e-9)
    np.testing.assert_allclose(at["max_contact_pressure_mpa"], at["max_contact_pressure_mpa_ltca"], rtol=1e-9)
    # more load, more deflection: the mean stiffness grows with the torque (Hertzian contact)
    for _, part in sweep.groupby(["design", "condition"]):
        assert part.sort_values("torque_nmm")["mean_mesh_stiffness_n_per_m"].is_monotonic_increasing
    assert _has_inline_png(_metadata(chain, "load_sweep"), "pplte_over_torque")


def test_harris_map_around_the_optimum_passes_through_its_ltca(chain):
    harris = _load(chain, "harris_map")
    opt = design_from_table(_load(chain, "optimum_design")).pinion.tip_relief
    amounts = harris[harris["map"] == "amount"]
    assert sorted(set(amounts["tip_relief_amount_um"])) == [5.0, 6.0, 7.0]          # the [optimization] range
    assert set(amounts["tip_relief_length_mm"]) == {opt.length_mm}
    assert set(harris.loc[harris["map"] == "length", "tip_relief_amount_um"]) == {opt.amount_um}
    assert set(harris["condition"]) == CONDITIONS and set(harris["torque_nmm"]) == {100.0, DESIGN_TORQUE_NMM, 800.0}
    point = amounts[(amounts["tip_relief_amount_um"] == opt.amount_um) & (amounts["torque_nmm"] == DESIGN_TORQUE_NMM)]
    ltca = _load(chain, "optimum_ltca").set_index("condition")["pplte_um"]
    np.testing.assert_allclose(point.set_index("condition")["pplte_um"].loc[list(ltca.index)], ltca, rtol=1e-9)
    meta = _metadata(chain, "harris_map")
    assert meta["design"].value == "optimum" and "optimum" in meta["marked"].value
    assert _has_inline_png(meta, "harris_amount") and _has_inline_png(meta, "harris_length")


def test_tolerance_tables_agree_with_their_samples(chain):
    samples, summary = _load(chain, "tolerance_samples"), _load(chain, "tolerance_analysis")
    sens = _load(chain, "tolerance_sensitivity")
    assert set(samples["design"]) == ANALYSED["paper"] and samples.groupby("design").size().tolist() == [8, 8, 8]
    for design, part in samples.groupby("design"):
        stats = summary[(summary["design"] == design) & (summary["quantity"] == "pplte_um")].set_index("statistic")["value"]
        assert stats["p95"] == pytest.approx(np.quantile(part["pplte_um"], 0.95), rel=1e-12)
        assert stats["max"] == part["pplte_um"].max() and stats["std"] > 0          # the tolerances scatter it
    assert set(sens["tolerance"]) == {"horizontal_misalignment_deg", "vertical_misalignment_deg", "tip_relief_amount_um",
                                      "tip_relief_length_mm", "crowning_um"}
    assert _has_inline_png(_metadata(chain, "tolerance_analysis"), "pplte_distribution")
    sens_meta = _metadata(chain, "tolerance_sensitivity")
    assert all(_has_inline_png(sens_meta, f"sensitivity_{d}") for d in ANALYSED["paper"])   # one figure per design


def test_tolerances_of_zero_width_give_the_nominal_ltca(chain):
    """The variant's [tolerances] has no tolerance: every sample is its ideal condition."""
    samples = _load(chain, "tolerance_samples", "variant")
    ideal = _ltca(chain, "variant").query("condition == 'ideal'").set_index("design")["pplte_um"]
    assert set(samples["design"]) == ANALYSED["variant"] and len(samples) == 16
    assert _load(chain, "tolerance_sensitivity", "variant").empty
    np.testing.assert_allclose(samples["pplte_um"], ideal.loc[samples["design"]].to_numpy(), rtol=1e-9)


def test_modes_agree_with_the_dynamic_sweep(chain):
    modes, campbell = _load(chain, "modal_analysis"), _load(chain, "campbell_crossings")
    shapes = _load(chain, "mode_shapes")
    assert set(modes["design"]) == ANALYSED["paper"] and set(modes["condition"]) == CONDITIONS
    assert len(shapes) == len(modes) * shapes["dof"].nunique()
    mesh = modes.loc[modes.groupby(["design", "condition"])["mesh_strain_energy_share"].idxmax()]
    dyn = _load(chain, "dynamic_summary").merge(mesh, on=["design", "condition"], suffixes=("", "_modal"))
    assert len(dyn) == 9
    np.testing.assert_allclose(dyn["natural_frequency_hz_modal"], dyn["natural_frequency_hz"], rtol=1e-6)
    # a crossing is where a mesh order h z1 n / 60 meets a natural frequency, inside the sweep (10000-30000 rpm)
    assert len(campbell) and campbell["crossing_speed_rpm"].between(10000, 30000).all()
    np.testing.assert_allclose(campbell["order"] * 20 * campbell["crossing_speed_rpm"] / 60,
                               campbell["natural_frequency_hz"], rtol=1e-12)
    meta = _metadata(chain, "modal_analysis")
    assert _has_inline_png(meta, "campbell_original") and _has_inline_png(meta, "campbell_optimum")


def test_robust_optimum_is_analysed_beside_the_optimum_on_the_study_s_samples(chain):
    """[optimization] objective "robust" (P95 over [tolerances]): its design is analysed by every later
    stage beside `optimum`; the study and the tolerance analysis draw the same samples, so the study's
    objective P95(robust_optimum) / P95(base design) is the analysis's ratio of the two P95s."""
    robust = _load(chain, "robust_optimum_design")
    assert set(robust["design"]) == {"robust_optimum"} and set(robust["member"]) == {"pinion", "gear"}
    assert _load(chain, "robust_optimum_design", "variant").empty
    for name, designs in ANALYSED.items():
        optima = designs - {"original"}
        for asset in ("optimum_ltca", "dynamic_summary", "load_sweep", "tolerance_samples", "modal_analysis"):
            got = set(_load(chain, asset, name)["design"]) & {"optimum", "robust_optimum"}
            assert got == optima, (name, asset, got)
    summary = _load(chain, "tolerance_analysis")
    p95 = summary[(summary["quantity"] == "pplte_um") & (summary["statistic"] == "p95")].set_index("design")["value"]
    objective = _metadata(chain, "robust_optimum_design")["best_objective"].value
    assert objective == pytest.approx(p95["robust_optimum"] / p95["original"], rel=1e-9)


def test_dynamics_over_load_at_the_design_torque_is_the_dynamic_summary(chain):
    """The asset repeats the sweep at three torques of the file's torque_sweep_nmm; at the design
    torque its natural frequency and peak equal the dynamic sweep's (dynamic_summary) for every
    analysed design and condition, and the natural frequency rises with the torque (the mesh
    stiffens with load)."""
    over = _load(chain, "dynamics_over_load")
    summary = _load(chain, "dynamic_summary")
    assert set(over["design"]) == ANALYSED["paper"] and set(over["condition"]) == CONDITIONS
    assert sorted(over["pinion_torque_nmm"].unique()) == [100.0, DESIGN_TORQUE_NMM, 800.0]
    at_design = over[over["pinion_torque_nmm"] == DESIGN_TORQUE_NMM].merge(
        summary, on=["design", "condition"], suffixes=("", "_sweep"))
    assert len(at_design) == len(ANALYSED["paper"]) * len(CONDITIONS)
    for column in ("natural_frequency_hz", "peak_rms_acceleration_mps2"):
        np.testing.assert_allclose(at_design[column], at_design[f"{column}_sweep"], rtol=1e-9)
    for _, rows in over.groupby(["design", "condition"]):
        assert rows.sort_values("pinion_torque_nmm")["natural_frequency_hz"].is_monotonic_increasing
    assert _has_inline_png(_metadata(chain, "dynamics_over_load"), "peak_rms_over_torque")
