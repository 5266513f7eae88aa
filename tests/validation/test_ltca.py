"""LTCA checks: load balance, symmetry, agreement with the plain reference contact solver,
convergence in mesh positions and face slices."""


import numpy as np
import pytest

from gear_core import contact, ltca
from gear_core.config import Design, LTCASettings, load_experiment

PAPER = "experiments/paper_2022/gear_set.toml"
#: complementarity tolerance on the loaded separation (m): a few times the solver's 1e-11 m
COMPLEMENTARITY_M = 1e-10


@pytest.fixture(scope="module")
def paper(shared_compliance):
    exp = load_experiment(PAPER)
    return exp, ltca.ContactModel.from_experiment(exp, shared_compliance(exp))


def loaded_separation_m(model, sep, state, consistent=False):
    """s = g + C F + u - d at every candidate point (the full matrices of all pairs, rim coupling
    u_k = sum_v M_kv T_v), with the contact blocks of the solver's half-widths, or (consistent)
    with those recomputed from the final loads: one more fixed-point step."""
    offsets = np.broadcast_to(model.grid.pair_offset, sep.gap_m.shape[:2])
    bending, radius, coupling = model._blocks(sep.gap_m, sep.pinion_roll_m, sep.gear_roll_m, sep.corner,
                                              offsets=offsets)
    H, _ = model._contact_fn(radius)(state.loads_n, half_width_m=None if consistent else state.half_width_m)
    u = np.einsum("bkv,bv->bk", coupling, state.loads_n.sum(axis=2))
    return sep.gap_m + np.einsum("bkij,bkj->bki", bending + H, state.loads_n) + u[..., None] - state.lte_m[:, None, None]


@pytest.mark.parametrize("design", ["original", "paper_optimum"])
def test_load_balance_and_complementarity_at_every_position(paper, design):
    """sum F = F_n at every position, and the contact conditions of Conry & Seireg hold at every
    point that can touch: F >= 0, loaded separation s >= 0, F s = 0 (s = 0 where loaded), to
    1e-10 m with the contact blocks the solver converged on (its tolerance on the approach is
    1e-11 m), and to 1e-9 m with the blocks recomputed from the final loads (the half-widths lag
    one fixed-point step behind the loads; measured 7e-10 m, 0.07 % of the deflection)."""
    exp, model = paper
    for cond in exp.conditions.values():
        sep = model.separation(exp.designs[design], cond, exact=True)
        state = model.solve(sep)
        total = state.loads_n.sum(axis=(1, 2))
        assert np.abs(total / model.force_n - 1).max() < 1e-9
        can_touch = np.isfinite(sep.gap_m)
        loaded = state.loads_n > 0
        assert (state.loads_n >= 0).all() and loaded.any() and not (loaded & ~can_touch).any()
        for consistent, tol in ((False, COMPLEMENTARITY_M), (True, 10 * COMPLEMENTARITY_M)):
            s = loaded_separation_m(model, sep, state, consistent)
            assert s[can_touch & ~loaded].min() > -tol
            assert np.abs(s[loaded]).max() < tol


def test_symmetric_case_gives_symmetric_loads(paper):
    exp, model = paper
    sep = model.separation(exp.designs["original"], exp.conditions["ideal"], exact=True)
    state = model.solve(sep)
    loads = state.loads_n
    assert np.abs(loads - loads[..., ::-1]).max() < 1e-9 * model.force_n
    # and a vertical misalignment breaks the symmetry
    tilted = model.solve(model.separation(exp.designs["original"], exp.conditions["vertical"], exact=True))
    assert np.abs(tilted.loads_n - tilted.loads_n[..., ::-1]).max() > 1e-3 * model.force_n


def test_batched_solver_matches_reference_solver(paper):
    """The fast batched active set against a plain readable solver (contact.solve_contact_reference)
    on the same compliance matrix: the full matrix of all pairs at a position (rim coupling between
    the pairs included), the contact blocks frozen at the converged half-widths."""
    exp, model = paper
    sep = model.separation(exp.designs["paper_optimum"], exp.conditions["vertical"], exact=True)
    state = model.solve(sep)
    offsets = np.broadcast_to(model.grid.pair_offset, sep.gap_m.shape[:2])
    bending, radius, coupling = model._blocks(sep.gap_m, sep.pinion_roll_m, sep.gear_roll_m, sep.corner,
                                              offsets=offsets)
    assert coupling is not None and coupling.max() > 0
    fn = model._contact_fn(radius)
    H, _ = fn(state.loads_n)
    checked = 0
    for p in range(0, sep.gap_m.shape[0], 9):
        pairs = [k for k in range(sep.gap_m.shape[1]) if np.isfinite(sep.gap_m[p, k]).all()
                 and state.loads_n[p, k].sum() > 0]
        n = sep.gap_m.shape[2]
        C = np.zeros((n * len(pairs), n * len(pairs)))
        for a, k in enumerate(pairs):
            for b, m in enumerate(pairs):
                C[a * n:(a + 1) * n, b * n:(b + 1) * n] = bending[p, k] + H[p, k] if a == b else coupling[p, k, m]
        gap = np.concatenate([sep.gap_m[p, k] for k in pairs])
        loads_ref, approach_ref = contact.solve_contact_reference(C, gap, model.force_n)
        # the fast solve re-evaluated with the frozen blocks: same problem, same answer
        fast = ltca.solve_loaded_contact(sep.gap_m[p:p + 1, pairs], (bending + H)[p:p + 1, pairs],
                                         None,
                                         model.force_n, coupling_m_per_n=coupling[p:p + 1][:, pairs][:, :, pairs])
        assert fast.lte_m[0] == pytest.approx(approach_ref, rel=1e-9)
        assert np.abs(fast.loads_n[0].ravel() - loads_ref).max() < 1e-8 * model.force_n
        # and the model's own solve (pruned, on the points that can touch, contact blocks iterated) lands on it too
        assert state.lte_m[p] == pytest.approx(approach_ref, abs=2e-11)   # the tolerance of its iteration
        checked += 1
    assert checked >= 5


@pytest.fixture(scope="module")
def sixty_slices(paper):
    """The paper pair with 60 face slices: its compliance, and models at 64 and 128 positions."""
    exp, _ = paper
    e = exp.model_copy(update={"ltca": LTCASettings(positions=64, face_slices=60)})
    model = ltca.ContactModel.from_experiment(e)
    fine = ltca.ContactModel(model.pair, model.youngs_modulus_pa, model.poisson_ratio,
                             LTCASettings(positions=128, face_slices=60), model.compliance, model.force_n)
    return model, fine


def test_pplte_converges_in_positions_and_slices(paper, sixty_slices):
    exp, coarse = paper
    _, fine = sixty_slices
    a = coarse.evaluate(exp.designs["original"], exp.conditions).set_index("condition")
    b = fine.evaluate(exp.designs["original"], exp.conditions).set_index("condition")
    rel = (a["pplte_um"] - b["pplte_um"]).abs() / b["pplte_um"]
    assert (rel < 0.01).all(), rel.to_dict()


@pytest.mark.parametrize("condition", ["ideal", "vertical"])
def test_flank_pressure_away_from_the_face_ends_does_not_depend_on_the_slices(paper, sixty_slices, condition):
    """An uncrowned, unmodified face: max_contact_pressure_mpa (the flank away from the face ends)
    changes by less than 5 % from 30 to 60 slices (measured 0.2 % aligned, 3 % under 0.06 deg
    vertical misalignment, where the load rises towards the face end), while the end-slice value
    max_edge_pressure_mpa rises with the refinement (the sharp face end is a singularity of the
    half-space)."""
    exp, coarse = paper
    sixty, _ = sixty_slices
    cond = exp.conditions[condition]
    a, b = (m.analyse(Design(), cond).summary for m in (coarse, sixty))
    assert b["max_contact_pressure_mpa"] == pytest.approx(a["max_contact_pressure_mpa"], rel=0.05)
    assert b["max_edge_pressure_mpa"] > a["max_edge_pressure_mpa"]
    assert a["max_edge_pressure_mpa"] > a["max_contact_pressure_mpa"]
    assert a["tip_edge_load_share"] > 0 and a["corner_contact"]      # unrelieved: tip corners carry load


def test_evaluate_and_analyse_report_the_same_figures(paper):
    """The optimiser's objective (evaluate: all conditions in one batch) and the reported LTCA
    (analyse, one condition at a time) come from one summary function: on the same (superposed)
    separation they agree to the solver's rounding."""
    exp, model = paper
    design = exp.designs["paper_optimum"]
    batch = model.evaluate(design, exp.conditions).set_index("condition")
    for name, cond in exp.conditions.items():
        single = model.analyse(design, cond, exact=False).summary
        for key, value in batch.loc[name].items():
            assert single[key] == pytest.approx(value, rel=1e-9, abs=1e-12), key


def test_rim_coupling_solve_matches_the_full_matrix_reference():
    """Pair-to-pair coupling through the bodies (a uniform shift of pair k's contact line per
    newton on pair k') solved in closed form per position equals the reference solver on the full
    matrix blockdiag(C_k) + M_kk' 1 1^T."""
    rng = np.random.default_rng(7)
    n, pairs = 12, 2
    z = np.linspace(-1, 1, n)
    blocks = np.stack([2e-8 * np.exp(-np.abs(z[:, None] - z[None, :]) / 0.4) + 1e-8 * np.eye(n)
                       for _ in range(pairs)])
    gap = np.stack([2e-6 * z**2, 2e-6 * z**2 + 0.3e-6]) + 1e-8 * rng.random((pairs, n))
    coupling = np.array([[0.0, 3e-9], [3e-9, 0.0]])
    force = 40.0
    full = np.zeros((pairs * n, pairs * n))
    for k in range(pairs):
        for m in range(pairs):
            full[k * n:(k + 1) * n, m * n:(m + 1) * n] = blocks[k] if k == m else coupling[k, m]
    loads_ref, approach_ref = contact.solve_contact_reference(full, gap.ravel(), force)
    fast = ltca.solve_loaded_contact(gap[None], blocks[None],
                                     None, force,
                                     coupling_m_per_n=coupling[None])
    assert fast.lte_m[0] == pytest.approx(approach_ref, rel=1e-9)
    assert np.abs(fast.loads_n[0].ravel() - loads_ref).max() < 1e-8 * force
    # the coupling matters: without it the approach is smaller
    free = ltca.solve_loaded_contact(gap[None], blocks[None],
                                     None, force)
    assert free.lte_m[0] < fast.lte_m[0] - 1e-9


@pytest.mark.slow
def test_another_pair_profile_shifted_and_heavily_loaded():
    """Not the paper's pair: m = 2 mm, 23 / 41 teeth with profile shifts +0.2 / -0.1 at a
    non-standard centre distance, 18 mm face, 385 N/mm: the compliance builds, the load balance
    holds, and the loaded TE is of the order of the load over the ISO mesh stiffness."""
    import tomllib

    from gear_core.config import parse_experiment

    data = tomllib.load(open(PAPER, "rb"))
    data["rack"]["module_mm"] = 2.0
    data["pinion"].update(teeth=23, face_width_mm=20.0, profile_shift=0.2)
    data["gear"].update(teeth=41, face_width_mm=18.0, profile_shift=-0.1)
    data["assembly"]["center_distance_mm"] = 64.2
    data["operating"]["pinion_torque_nmm"] = 150000.0
    data["ltca"] = {"positions": 32, "face_slices": 15}
    exp = parse_experiment(data, "other-pair")
    model = ltca.ContactModel.from_experiment(exp)
    res = model.analyse(exp.designs["original"], exp.conditions["vertical"])
    assert res.summary["load_balance_error"] < 1e-9
    # c_gamma_alpha of ISO 6336 is about 20 N/(mm um): LTE ~ F_n / (20 b) within a factor 2
    expected = model.force_n / (20e9 * 18e-3)
    assert 0.5 * expected < res.summary["mean_lte_um"] * 1e-6 < 2.0 * expected


def test_premature_and_prolonged_contact_is_found_and_grows_with_load(paper):
    """Unrelieved teeth: deflection brings the pairs just outside the theoretical path of contact
    into contact at their tip corners. A loaded off-path pair obeys the contact condition (its
    unloaded gap is below the loaded approach, e <= LTE since C p >= 0), the loaded path reaches
    further at ten times the load, and the paper's tip relief (C_a 6 um) removes it at 8 N/mm."""
    exp, model = paper
    design, cond = exp.designs["original"], exp.conditions["ideal"]
    res = model.analyse(design, cond)
    assert res.summary["premature_contact"]
    sep = model.separation(design, cond, exact=True)
    pr = model.pair
    nominal = pr.start_roll_m + pr.pinion.base_radius_m * model.grid.pinion_angle_rad[:, None] \
        + model.grid.pair_offset[None, :] * pr.base_pitch_m
    pair_load = model.solve(sep).loads_n.sum(axis=2)
    off = (pair_load > 1e-6 * model.force_n) & ((nominal < pr.start_roll_m - 1e-9) | (nominal > pr.end_roll_m + 1e-9))
    assert off.any()
    lte = res.lte["lte_um"].to_numpy()[:, None] * 1e-6
    assert (np.nanmin(sep.gap_m, axis=2)[off] <= np.broadcast_to(lte, off.shape)[off] + 1e-12).all()
    heavy = ltca.ContactModel(pr, model.youngs_modulus_pa, model.poisson_ratio, model.settings, model.compliance,
                              10 * model.force_n)
    big = heavy.analyse(design, cond).summary
    assert big["contact_before_path_mm"] > res.summary["contact_before_path_mm"]
    assert big["contact_after_path_mm"] > res.summary["contact_after_path_mm"]
    relieved = model.analyse(exp.designs["paper_optimum"], cond).summary
    assert not relieved["premature_contact"] and relieved["contact_after_path_mm"] == 0.0


def test_samples_that_differ_in_their_gaps_match_single_solves(paper):
    """evaluate_gaps (batched samples, warm-started from the nominal solution) against one solve
    per sample: the same PPLTE to 1e-4 um and peak pressure to 0.1 % (the two iterations stop at
    different points within the solver's tolerance on the approach, 1e-11 m; the local loads
    differ by up to 0.03 %), and zero added gap is the nominal LTCA."""
    from gear_core.config import Condition
    from gear_core.tca import Separation, projected_misalignment_m

    exp, model = paper
    base = model.separation(exp.designs["paper_optimum"], exp.conditions["ideal"])
    face = model.grid.face_m + base.face_offset_m
    tilts = [(0.0, 0.0), (0.06, 0.0), (0.0, -0.06), (0.03, 0.05), (-0.05, 0.02)]
    gaps = np.stack([base.gap_m + projected_misalignment_m(model.pair, Condition(horizontal_misalignment_deg=h,
                                                                                    vertical_misalignment_deg=v), face)
                     for h, v in tilts])
    batch = model.evaluate_gaps(base, gaps, chunk_positions=128)
    assert list(batch["sample"]) == list(range(len(tilts)))
    for i, gap in enumerate(gaps):
        sep = Separation(base.grid, gap, base.pinion_roll_m, base.gear_roll_m, base.corner, None, base.face_offset_m)
        single = ltca.summarise(model, sep, model.solve(sep))
        assert batch["pplte_um"][i] == pytest.approx(single["pplte_um"], abs=1e-4)
        assert batch["max_contact_pressure_mpa"][i] == pytest.approx(single["max_contact_pressure_mpa"], rel=1e-3)
    nominal = model.evaluate(exp.designs["paper_optimum"], {"ideal": exp.conditions["ideal"]})
    assert batch["pplte_um"][0] == pytest.approx(nominal["pplte_um"][0], abs=1e-9 * 1e6)


def test_steel_pinion_on_a_polymer_gear_uses_both_materials(paper):
    """[gear.material] of a polymer: the contact modulus is 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2
    (Johnson 1985, eq. 4.22) with each member's own material, and the LTCA's slice pressure is the
    Hertz line pressure sqrt(w E* / (pi R)) of that E*, far below the steel pair's."""
    import tomllib

    from gear_core import contact
    from gear_core.config import parse_experiment

    exp, steel = paper
    data = tomllib.load(open(PAPER, "rb"))
    data["gear"]["material"] = {"youngs_modulus_gpa": 3.0, "poisson_ratio": 0.35}
    mixed = parse_experiment(data, "steel-polymer")
    model = ltca.ContactModel.from_experiment(mixed, steel.compliance)
    e_star = 1.0 / ((1 - 0.3**2) / 206e9 + (1 - 0.35**2) / 3e9)
    assert model.e_star_pa == pytest.approx(e_star, rel=1e-12)
    res = model.analyse(exp.designs["paper_optimum"], exp.conditions["ideal"])
    flank = res.load_distribution[~res.load_distribution["corner_contact"]]
    row = flank.loc[flank["pressure_mpa"].idxmax()]
    radius = contact.reduced_radius_m(row["pinion_roll_mm"] * 1e-3, row["gear_roll_mm"] * 1e-3)
    w = row["load_intensity_n_per_mm"] * 1e3
    # to 1e-4: the half-width is the one of the last contact-block update (solver tolerance)
    assert row["pressure_mpa"] * 1e6 == pytest.approx(float(np.sqrt(w * e_star / (np.pi * radius))), rel=1e-4)
    assert res.summary["max_contact_pressure_mpa"] < 0.3 * steel.analyse(exp.designs["paper_optimum"],
                                                                          exp.conditions["ideal"]).summary["max_contact_pressure_mpa"]
    assert res.summary["iso_single_pair_stiffness_n_per_mm_um"] < 0.05 * steel.iso_stiffness["c_prime"]


@pytest.mark.parametrize("design", ["original", "paper_optimum"])
def test_tangent_stiffness_is_converged_in_the_solver_tolerance(paper, design):
    """The tangent stiffness dF / dLTE is a difference of two solves 1e-3 apart in load, so the
    solver's stopping error enters it about a thousand times magnified: per position it is within
    1e-4 of the same step solved to 1e-15 m (both ends), three conditions."""
    exp, model = paper
    step = ltca.results.TANGENT_STEP
    for cond in exp.conditions.values():
        result = model.analyse(exp.designs[design], cond)
        sep = model.separation(exp.designs[design], cond, exact=True)
        low = model.solve(sep, tol_m=1e-15)
        high = model.solve(sep, model.force_n * (1 + step), tol_m=1e-15)
        reference = model.force_n * step / (high.lte_m - low.lte_m)
        got = result.lte["stiffness_tangent_n_per_m"].to_numpy()
        assert np.abs(got / reference - 1).max() < 1e-4
