"""The phasefield command: validated input, history + sidecar + pictures for a short run."""

import copy
import json

import numpy as np
import pandas as pd
import pytest

from helpers import kill_and_rerun as _kill_and_rerun
from solver.run.phasefield import run_phasefield

SHORT = {"geometry": {"crack": "cross", "a": 0.1, "D": 4.0, "H": 1.0},
         "material": {"nu": 0.45},
         "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.025, "h_over_eps": 0.25},
         "stretches": {"values": [1.005, 1.01]}}


def test_short_run_writes_history_fields_and_picture(tmp_path):
    side = run_phasefield(SHORT, tmp_path / "out", progress=None)
    assert side["status"] == "ok"
    df = pd.read_csv(tmp_path / "out" / "history.csv")
    assert list(df.stretch) == pytest.approx([1.005, 1.01])
    assert (df.force > 0).all() and df.force.is_monotonic_increasing
    assert (df.min_z <= 1.0).all() and (df.dissipated_energy >= 0).all()
    saved = json.loads((tmp_path / "out" / "phasefield.json").read_text())
    assert saved["h_paths"] <= 0.25 * 0.025 * 1.5          # the mesh really is that fine there
    assert saved["nucleation"]["delta"] > 0 and saved["irreversibility"] == "strict"
    assert saved["force_peak"] == {"stretch": pytest.approx(1.01), "force": pytest.approx(df.force[1], rel=1e-6),
                                   "passed": False}       # still rising at the last step
    for name in ("fields.xdmf", "z.png"):
        assert (tmp_path / "out" / name).stat().st_size > 1000


def test_time_limit_ends_the_run_with_its_status_and_rows(tmp_path):
    """A run past solver.time_limit stops between passes: status "timeout", rows kept."""
    case = {**SHORT, "stretches": {"values": [1.005, 1.01, 1.015, 1.02]},
            "solver": {"time_limit": 1e-3}, "output": {"fields": False, "picture": False}}
    side = run_phasefield(case, tmp_path / "pf", progress=None)
    assert side["status"] == "timeout"
    assert "wall-time limit of 0.001 s (solver.time_limit) reached after λ = 1" in side["reason"]
    hist = pd.read_csv(tmp_path / "pf" / "history.csv")
    assert len(hist) < 4 and json.loads((tmp_path / "pf" / "phasefield.json").read_text())["status"] == "timeout"


def test_a_failed_run_says_what_its_last_converged_state_looks_like(tmp_path):
    """u Newton allowed one iteration and one cut-back: the first step fails, the run ends
    `failed` with no rows, and the reason gives the evidence of the last converged state (the
    undeformed layer: det F = 1, a regular Jacobian)."""
    case = {**SHORT, "solver": {"max_newton": 1, "max_cutbacks": 1},
            "output": {"fields": False, "picture": False}}
    side = run_phasefield(case, tmp_path / "pf", progress=None)
    assert side["status"] == "failed"
    reason = side["reason"]
    assert "Newton did not converge" in reason and "the smallest det F is 1 at" in reason, reason
    assert "smallest |eigenvalue|" in reason and "bifurcates" not in reason, reason
    assert len(pd.read_csv(tmp_path / "pf" / "history.csv")) == 0


def test_pass_budget_ends_the_run_at_the_same_step_however_busy_the_machine(tmp_path):
    """solver.max_total_passes bounds the work, not the time: a run given the passes of its
    first two steps ends with status "budget" after exactly those two rows, equal to the first
    two rows of the unbounded run."""
    case = {**SHORT, "stretches": {"values": [1.005, 1.01, 1.015]},
            "output": {"fields": False, "picture": False}}
    run_phasefield(case, tmp_path / "full", progress=None)
    full = pd.read_csv(tmp_path / "full" / "history.csv")
    budget = int(full.passes[:2].sum())
    side = run_phasefield({**case, "solver": {"max_total_passes": budget}}, tmp_path / "cut", progress=None)
    assert side["status"] == "budget"
    assert side["reason"] == (f"budget of {budget} staggered passes (solver.max_total_passes) used up "
                              f"after λ = 1.01")
    cut = pd.read_csv(tmp_path / "cut" / "history.csv")
    assert len(cut) == 2
    assert cut.force.to_numpy() == pytest.approx(full.force[:2].to_numpy(), rel=1e-12)


def test_killed_run_resumes_from_its_checkpoint(tmp_path):
    """SIGKILL after two completed steps, start again: the run resumes from the checkpoint and
    ends with the same history as an uninterrupted run (to the staggered tolerance)."""
    case = {**SHORT, "material": {"nu": 0.4995},
            "stretches": {"values": [1.004, 1.008, 1.012, 1.014, 1.016]}}
    ckpt = tmp_path / ".killed.checkpoint"
    res = _kill_and_rerun(case, tmp_path, lambda: sorted(ckpt.glob("step-*[0-9]")) >= [ckpt / "step-000002"],
                          within=300, after_kill=lambda: not (tmp_path / "killed").exists())
    assert res.returncode == 0, res.stderr[-2000:]
    side = json.loads((tmp_path / "killed" / "phasefield.json").read_text())
    assert side["resumed_from"] is not None and side["resumed_from"] >= 1.008
    assert not ckpt.exists()                              # removed once the run is complete
    ref = run_phasefield(case, tmp_path / "ref", progress=None)
    assert ref["status"] == "ok"
    a = pd.read_csv(tmp_path / "ref" / "history.csv")
    b = pd.read_csv(tmp_path / "killed" / "history.csv")
    assert list(b.stretch) == pytest.approx(list(a.stretch))
    assert b.force.values == pytest.approx(a.force.values, rel=1e-4)
    assert b.min_z.values == pytest.approx(a.min_z.values, abs=1e-3)


@pytest.mark.mpi
@pytest.mark.parametrize("first, then", [(2, 2), (1, 2)], ids=["2-then-2", "1-then-2"])
def test_a_run_killed_resumes_on_two_ranks(first, then, tmp_path):
    """Every process SIGKILLed after two completed steps (of mpirun -n 2, or of a serial run),
    the same command again under mpirun -n 2: the run resumes from its checkpoint, whose arrays
    each rank takes up by the dofs' partition-independent keys (the partitioner does not give
    the same partition twice), and ends with the history of an uninterrupted serial run (to
    the staggered tolerance, as on one rank)."""
    case = {**SHORT, "material": {"nu": 0.4995},
            "stretches": {"values": [1.004, 1.008, 1.012, 1.014, 1.016]}}
    ckpt = tmp_path / ".killed.checkpoint"
    mpirun = ("mpirun", "-n", "2")
    res = _kill_and_rerun(case, tmp_path, lambda: sorted(ckpt.glob("step-*[0-9]")) >= [ckpt / "step-000002"],
                          within=300, after_kill=lambda: not (tmp_path / "killed").exists(),
                          launcher=mpirun if first == 2 else (), relauncher=mpirun)
    assert res.returncode == 0, res.stderr[-2000:]
    side = json.loads((tmp_path / "killed" / "phasefield.json").read_text())
    assert side["resumed_from"] is not None and side["resumed_from"] >= 1.008
    assert side["mesh"]["n_ranks"] == then
    assert not ckpt.exists()
    assert run_phasefield(case, tmp_path / "ref", progress=None)["status"] == "ok"
    a = pd.read_csv(tmp_path / "ref" / "history.csv")
    b = pd.read_csv(tmp_path / "killed" / "history.csv")
    assert list(b.stretch) == pytest.approx(list(a.stretch))
    assert b.force.values == pytest.approx(a.force.values, rel=1e-4)
    assert b.min_z.values == pytest.approx(a.min_z.values, abs=1e-3)


def test_a_checkpoint_of_another_mesh_is_refused_and_kept(tmp_path):
    """A checkpoint whose dof keys name no dof of the run's mesh (here: the saved keys negated):
    exit 2 with one message naming --out and what is missing, the checkpoint left in place, no
    result written."""
    import dolfinx

    case = {**SHORT, "stretches": {"values": [1.004, 1.008, 1.012, 1.016]},
            "output": {"fields": False, "picture": False}}
    ckpt = tmp_path / ".killed.checkpoint"

    def foreign():
        step = sorted(ckpt.glob("step-*[0-9]"))[-1]
        with np.load(step / "rank0.npz") as data:
            arrays = {k: data[k] for k in data.files}
        arrays["keys_w"] = -1 - arrays["keys_w"]
        np.savez(step / "rank0.npz", **arrays)
        return not (tmp_path / "killed").exists()

    res = _kill_and_rerun(case, tmp_path, lambda: sorted(ckpt.glob("step-*[0-9]")) >= [ckpt / "step-000001"],
                          within=300, after_kill=foreign)
    assert res.returncode == 2, res.stderr[-2000:]
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith(f"solver: error: invalid --out = '{tmp_path / 'killed'}': its checkpoint "
                               f"{ckpt} does not fit this run's mesh (dof key "), lines[0]
    assert (f"of w is in no saved part; written with dolfinx {dolfinx.__version__}, read with dolfinx "
            f"{dolfinx.__version__}); move the checkpoint away to start from λ = 1") in lines[0], lines[0]
    assert not (tmp_path / "killed").exists() and sorted(ckpt.glob("step-*[0-9]"))


@pytest.mark.mpi
def test_two_ranks_give_the_same_phase_field(tmp_path):
    """mpirun -n 2 against one rank, with the tips damaging (min z ≈ 0.84): same history."""
    import os
    import subprocess
    import sys

    import yaml

    case = {**SHORT, "geometry": {**SHORT["geometry"], "D": 10.0}, "material": {"nu": 0.4995},
            "stretches": {"values": [1.006, 1.01, 1.012]}}
    cfg = tmp_path / "case.yaml"
    cfg.write_text(yaml.safe_dump(case))
    env = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_btl": "^tcp", "OPENBLAS_NUM_THREADS": "1"}
    for n, out in ((1, "one"), (2, "two")):
        cmd = [sys.executable, "-m", "solver", "phasefield", "--config", str(cfg), "--quiet",
               "--out", str(tmp_path / out)]
        res = subprocess.run((["mpirun", "-n", "2"] if n == 2 else []) + cmd, env=env,
                             capture_output=True, text=True, timeout=600)
        assert res.returncode == 0, res.stderr[-2000:]
    a = pd.read_csv(tmp_path / "one" / "history.csv")
    b = pd.read_csv(tmp_path / "two" / "history.csv")
    assert a.min_z.iloc[-1] < 0.9
    for col in ("force", "dissipated_energy", "min_z"):
        assert b[col].values == pytest.approx(a[col].values, rel=1e-6)


def test_poker_chip_without_precrack_nucleates_at_the_centre(tmp_path):
    """No pre-crack (poker chip, ν = 0.4995, D/H = 10): the hydrostatic tension peaks at the
    centre, and that is where z first falls below 0.5 (within 2h), at λ ≈ 1.016; before, z
    stays above 0.9 everywhere (the plate corners damage only slightly)."""
    case = {"geometry": {"crack": "none", "D": 10.0, "H": 1.0, "refine": [[0.0, 0.0, 0.5, 0.0]]},
            "material": {"nu": 0.4995},
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33},
            "stretches": {"values": [1.01, 1.014, 1.016, 1.018]},
            "output": {"fields": False, "picture": False}}
    side = run_phasefield(case, tmp_path / "pc", progress=None)
    assert side["status"] == "ok", side["reason"]
    df = pd.read_csv(tmp_path / "pc" / "history.csv")
    first = df[df.min_z < 0.5].iloc[0]
    assert first.stretch == pytest.approx(1.016)
    assert np.hypot(first.min_z_x, first.min_z_y) < 2 * side["h_paths"]
    assert (df[df.stretch < first.stretch].min_z > 0.9).all()


NATURAL_RUBBER_STRETCHES = [1.07, 1.08, 1.09, 1.1, 1.105, 1.11]


def _natural_rubber_case(refine):
    """The paper's Fig. 1(e) layer (natural rubber, D/H = 5, no pre-crack) refined along
    `refine`, run to λ = 1.11."""
    return {"geometry": {"crack": "none", "D": 10.0, "H": 2.0, "refine": refine},
            "material": {"mu": 0.59, "nu": 0.4995},
            "fracture": {"Gc": 0.2, "sigma_ts": 2.0, "sigma_hs": 1.5, "eps": 0.02, "h_over_eps": 0.33},
            "stretches": {"values": NATURAL_RUBBER_STRETCHES},
            "output": {"fields": False, "picture": False}}


def _natural_rubber(refine, out, solver=None):
    """That run into `out` (with the `solver` keys given): (sidecar, history)."""
    side = run_phasefield({**_natural_rubber_case(refine), "solver": solver or {}}, out, progress=None)
    return side, pd.read_csv(out / "history.csv")


@pytest.fixture(scope="module")
def natural_rubber(tmp_path_factory):
    """Refined by hand where the crack goes: the axis and a line below the plate."""
    return _natural_rubber([[0.0, 0.0, 0.0, 0.98], [0.0, 0.97, 0.5, 0.97]], tmp_path_factory.mktemp("nr") / "nr")


def test_natural_rubber_layer_nucleates_near_the_plate_and_grows_vertically(natural_rubber):
    """The paper's Fig. 1(e): a natural-rubber layer with D/H = 5 (μ = 0.59 MPa, σ_hs = 1.5 MPa,
    Gent's cavitation pressure 5μ/2; σ_ts = 2 MPa) nucleates on the axis near the plate, not at
    the centre of the mid-plane (y = 0) nor at the free-edge corner (x = D/2), and the crack
    then grows vertically, along the load. Measured here: z < 0.5 first at (0, 0.89) mm
    (λ = 1.1); at λ = 1.11 the broken zone is 0.14 mm tall and 0.05 mm wide (half). In the
    workflow (finer λ steps, refined over 1.5 mm): (0, 0.90) mm, and 0.26 × 0.08 mm at 1.12."""
    side, df = natural_rubber
    assert side["status"] == "ok", side["reason"]
    assert side["refinement"]["meshes"] == []
    first = df[df.min_z < 0.5].iloc[0]
    assert first.min_z_x < 2 * side["h_paths"]
    assert 0.7 < first.min_z_y < 0.95          # plate at y = 1, mid-plane at y = 0
    last = df.iloc[-1]
    assert last.growth_V > 0.05 and last.growth_V > 2 * last.growth_H


MID_PLANE_ONLY = [[0.0, 0.0, 1.5, 0.0]]


@pytest.fixture(scope="module")
def natural_rubber_auto(tmp_path_factory):
    """Refined only along the mid-plane, where this layer does not break."""
    return _natural_rubber(MID_PLANE_ONLY, tmp_path_factory.mktemp("nr-auto") / "auto")


def test_a_crack_nucleated_off_the_refined_mesh_is_refined_and_the_run_stays_ok(natural_rubber, natural_rubber_auto):
    """The same layer refined only along the mid-plane, where it does not break: its crack
    nucleates near the plate in cells of 0.28 mm (`unresolved` at λ = 1.105), and the run goes
    on on a mesh refined where that damage went, from the state of λ = 1.07 carried over: at
    1.08 the coarse cells had begun to damage (z = 0.95). It ends `ok` and agrees with the
    mesh refined by hand: the same nucleation point (within 2h), force within 0.5 % and the
    broken zone's height within 5 % at every λ (measured: 0.13 % and 2.7 %)."""
    side, df = natural_rubber_auto
    assert side["status"] == "ok", side["reason"]
    meshes = side["refinement"]["meshes"]
    assert len(meshes) == 1 and meshes[0]["last_stretch"] == pytest.approx(1.105)
    assert meshes[0]["went_on_from"] == pytest.approx(1.07)
    assert "does not resolve ε" in meshes[0]["reason"] and "refined where the crack went" in side["reason"]
    assert side["mesh"]["n_cells"] > meshes[0]["n_cells"]
    hand_side, hand = natural_rubber
    h = hand_side["h_paths"]
    first, first_hand = df[df.min_z < 0.5].iloc[0], hand[hand.min_z < 0.5].iloc[0]
    assert first.stretch == first_hand.stretch
    assert np.hypot(first.min_z_x - first_hand.min_z_x, first.min_z_y - first_hand.min_z_y) < 2 * h
    assert df.force.values == pytest.approx(hand.force.values, rel=5e-3)
    grown = hand.growth_V > 0
    assert df.growth_V[grown].values == pytest.approx(hand.growth_V[grown].values, rel=0.05)


def test_damage_in_coarse_cells_is_refined_before_it_breaks(natural_rubber, natural_rubber_auto, tmp_path):
    """With solver.refine_below = 0.5 the same mid-plane-only mesh is given up on as soon as
    z < 0.5 in its coarse cells (λ = 1.1, min z = 0.24 there), one step before its broken zone
    (z < 0.05) gets there at λ = 1.105, and goes on from the same step (λ = 1.07). It ends `ok`
    with the history of the mesh refined by hand, to the tolerances of the default rule's test
    (measured: force 0.08 %, height of the broken zone 2.7 %)."""
    side, df = _natural_rubber(MID_PLANE_ONLY, tmp_path / "z05", solver={"refine_below": 0.5})
    assert side["status"] == "ok", side["reason"]
    meshes = side["refinement"]["meshes"]
    assert len(meshes) == 1 and meshes[0]["last_stretch"] == pytest.approx(1.1)
    assert natural_rubber_auto[0]["refinement"]["meshes"][0]["last_stretch"] == pytest.approx(1.105)
    assert meshes[0]["went_on_from"] == pytest.approx(1.07)
    assert "damage (z < 0.5, solver.refine_below) reached a cell of h" in meshes[0]["reason"]
    hand = natural_rubber[1]
    assert df.force.values == pytest.approx(hand.force.values, rel=5e-3)
    grown = hand.growth_V > 0
    assert df.growth_V[grown].values == pytest.approx(hand.growth_V[grown].values, rel=0.05)


def _saved_states(ckpt):
    """The state.json of each complete step in the checkpoint folder `ckpt` that reads now."""
    for step in ckpt.glob("step-*[0-9]"):
        try:
            yield json.loads((step / "state.json").read_text())
        except (OSError, ValueError):
            continue


def test_a_run_killed_after_its_refinement_resumes_on_the_refined_mesh(natural_rubber_auto, tmp_path):
    """SIGKILL once the checkpoint holds a step of the refined mesh, start again: the run
    resumes there (same mesh, same added paths, the first mesh given up on still recorded) and
    ends with the history of the uninterrupted run (force to 1e-4, the staggered tolerance)."""
    ckpt = tmp_path / ".killed.checkpoint"

    def refined_step_saved():
        return any(state.get("meta", {}).get("added") for state in _saved_states(ckpt))

    res = _kill_and_rerun(_natural_rubber_case(MID_PLANE_ONLY), tmp_path, refined_step_saved, within=600)
    assert res.returncode == 0, res.stderr[-2000:]
    side = json.loads((tmp_path / "killed" / "phasefield.json").read_text())
    ref_side, ref = natural_rubber_auto
    assert side["status"] == "ok" and side["resumed_from"] is not None
    assert side["refinement"] == ref_side["refinement"]
    assert side["mesh"]["n_cells"] == ref_side["mesh"]["n_cells"]
    df = pd.read_csv(tmp_path / "killed" / "history.csv")
    assert list(df.stretch) == pytest.approx(list(ref.stretch))
    assert df.force.values == pytest.approx(ref.force.values, rel=1e-4)


def test_a_run_killed_before_its_refinement_goes_on_from_the_same_step(natural_rubber_auto, tmp_path):
    """SIGKILL once the checkpoint holds λ = 1.09 (or 1.1): after the coarse cells near the
    plate began to damage (1.08), before the crack leaves the resolved mesh (1.105). Start
    again: the resumed run takes up the state kept for the refined mesh (λ = 1.07) and the
    record of where damage began, so its refined mesh goes on from the same step as the
    uninterrupted run's (not from λ = 1), and the history is the same (force to 1e-4, the
    staggered tolerance)."""
    ckpt = tmp_path / ".killed.checkpoint"

    def damaged_before_refinement():
        return any(len(state["rows"]) >= 3 and not state["meta"].get("added") and state["meta"].get("kept")
                   for state in _saved_states(ckpt))

    res = _kill_and_rerun(_natural_rubber_case(MID_PLANE_ONLY), tmp_path, damaged_before_refinement, within=600)
    assert res.returncode == 0, res.stderr[-2000:]
    side = json.loads((tmp_path / "killed" / "phasefield.json").read_text())
    ref_side, ref = natural_rubber_auto
    assert side["status"] == "ok" and 1.09 - 1e-9 <= side["resumed_from"] < 1.105
    assert side["refinement"] == ref_side["refinement"]
    assert side["refinement"]["meshes"][0]["went_on_from"] == pytest.approx(1.07)
    df = pd.read_csv(tmp_path / "killed" / "history.csv")
    assert list(df.stretch) == pytest.approx(list(ref.stretch))
    assert df.force.values == pytest.approx(ref.force.values, rel=1e-4)


def test_axisymmetric_poker_chip_nucleates_at_the_centre_later(tmp_path):
    """The same poker chip as a disc (axisymmetric, x = r): a crack again nucleates at the
    centre (z < 0.5 within 2.5ε of it), but later than in plane strain (λ ≈ 1.016 there): in a
    thin incompressible disc the material flows out radially, and the central pressure is about
    half that of the strip of the same width (3μεR²/H² against 6μεa²/H²). The force is the
    whole disc's, in N: at λ = 1.01 it is 29.3 N, 4 % below the thin-disc estimate
    πR²·E_a·(λ − 1) with E_a = E_0/(1 + E_0/K), E_0 = E(1 + 2S²), S = R/(2H) (checked to 15 %:
    an approximate formula, but a missing 2π or r weight would be off by far more)."""
    case = {"geometry": {"crack": "none", "D": 10.0, "H": 1.0, "refine": [[0.0, 0.0, 0.5, 0.0]]},
            "material": {"nu": 0.4995}, "kinematics": "axisymmetric",
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33},
            "stretches": {"values": [1.01, 1.02, 1.024, 1.028, 1.03]},
            "output": {"fields": False, "picture": False}}
    side = run_phasefield(case, tmp_path / "disc", progress=None)
    assert side["status"] == "ok", side["reason"]
    assert side["force_unit"] == "N"
    df = pd.read_csv(tmp_path / "disc" / "history.csv")
    first = df[df.min_z < 0.5].iloc[0]
    assert first.stretch > 1.016
    assert np.hypot(first.min_z_x, first.min_z_y) < 2.5 * 0.02
    assert (df[df.stretch < first.stretch].min_z > 0.99).all()
    mu, nu, R, H = 1.0, 0.4995, 5.0, 1.0
    E, K, S = 2 * mu * (1 + nu), 2 * mu * (1 + nu) / (3 * (1 - 2 * nu)), R / (2 * H)
    Ea = E * (1 + 2 * S ** 2)
    Ea = Ea / (1 + Ea / K)
    assert df.force.iloc[0] == pytest.approx(np.pi * R ** 2 * Ea * 0.01, rel=0.15)


def test_broken_band_carries_what_a_cut_with_the_same_profile_carries(tmp_path):
    """precrack: band is the uncut mesh with z = 0 within h of the arms (AT1 profile beyond),
    never healed; precrack: profiled is the geometric cut with the same band on it. Their
    difference is what broken material carries across the crack. With η = 1e-3 and the
    matched residual bulk stiffness η_κ = ημ/κ (1e-6 at ν = 0.4995) the band carries what the
    profiled cut carries to within 3 % (measured +0.7 %); with η_κ = η = 0.01 the broken band
    keeps a bulk modulus η_κκ ≈ 10μ and carries 68 % more. Against the bare cut the band is
    softer (measured −15 %): its diffuse tip lengthens this short crack (a = 5ε) by about ε."""
    case = {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0},
            "material": {"nu": 0.4995},
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33,
                         "eta": 1e-3, "eta_kappa": "matched"},
            "stretches": {"values": [1.005]}, "output": {"fields": False, "picture": False}}
    force = {}

    def run(name, pre, **fracture):
        c = copy.deepcopy(case)
        c["geometry"]["precrack"] = pre
        c["fracture"].update(fracture)
        side = run_phasefield(c, tmp_path / name, progress=None)
        assert side["status"] == "ok", side["reason"]
        force[name] = pd.read_csv(tmp_path / name / "history.csv").force.iloc[-1]
        return tmp_path / name

    for pre in ("geometric", "band", "profiled"):
        out = run(pre, pre)
        if pre != "geometric":
            snap = np.load(out / "snapshot.npz")
            X, z = snap["X"], snap["z"]
            on_arms = ((X[:, 1] < 1e-9) & (X[:, 0] <= 0.1)) | ((X[:, 0] < 1e-9) & (X[:, 1] <= 0.1))
            assert z[on_arms].max() < 1e-12               # the band is broken and stays so
            assert z[np.linalg.norm(X, axis=1) > 0.2].min() > 0.99
            hist = pd.read_csv(out / "history.csv")
            assert hist.growth_H.iloc[-1] == 0 and hist.growth_V.iloc[-1] == 0
    assert force["band"] == pytest.approx(force["profiled"], rel=0.03)
    assert 0.8 * force["geometric"] < force["band"] < force["geometric"]
    run("stiff", "band", eta=1e-2, eta_kappa=1e-2)
    assert force["stiff"] > 1.5 * force["profiled"]


def test_a_disc_whose_broken_material_carries_almost_nothing_breaks_by_a_penny_crack(tmp_path):
    """Fig. 1(c): the poker-chip disc (D/H = 10, ν = 0.4995, axisymmetric) with broken material
    that keeps η = 3e-3 of its shear stiffness and the matched bulk one (η_κ = ημ/κ) breaks in
    one unstable step into a penny-shaped crack: a broken zone (z < 0.05) on the axis, thin
    against its radius and parallel to the plates, while the force drops. Coarse: ε = 0.05 mm,
    h = ε/3 over the centre (measured: radius 0.76 mm, 0.033 mm thick, at λ = 1.0325; the force
    falls from 83.8 to 59.6 N). At ε = 0.02 mm the default η_κ = η = 0.01 leaves a diffuse zone
    instead (docs/findings.md); at this ε that contrast is not measured."""
    refine = [[0.0, 0.0, 2.0, 0.0], [0.0, 0.0, 0.0, 0.45], [0.0, 0.15, 1.0, 0.15], [0.0, 0.3, 1.0, 0.3]]
    case = {"geometry": {"crack": "none", "D": 10.0, "H": 1.0, "refine": refine},
            "material": {"nu": 0.4995}, "kinematics": "axisymmetric",
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.05, "h_over_eps": 0.333,
                         "eta": 3e-3, "eta_kappa": "matched"},
            "stretches": {"values": [1.01, 1.02, 1.025, 1.0275, 1.03, 1.0325, 1.035]},
            "stop": {"arm_growth": 0.3}, "solver": {"time_limit": None},
            "output": {"fields": False, "picture": False}}
    side = run_phasefield(case, tmp_path / "disc", progress=None)
    assert side["status"] == "ok", side["reason"]
    df = pd.read_csv(tmp_path / "disc" / "history.csv")
    broke = df[df.min_z < 0.05]
    assert len(broke) == 1                       # ends in the step that breaks it (stop at 0.3 mm)
    before, after = df.iloc[-2], df.iloc[-1]
    assert before.min_z > 0.05 and after.min_z == pytest.approx(0.0, abs=1e-9)
    assert after.extent_x > 0.3                  # radius, mm
    assert after.extent_y < 0.15 * after.extent_x  # thin: a penny, not a rounded cavity
    assert after.force < 0.9 * before.force
    snap = np.load(tmp_path / "disc" / "snapshot.npz")
    X, z = snap["X"], snap["z"]
    assert X[z < 0.05, 0].min() < 1e-9           # the broken zone reaches the axis: centred


def test_a_point_on_a_mirror_line_reads_zero_in_a_run_reason():
    """Where a crack nucleated and its size are stated to the µm, and a coordinate or a size on
    a mirror line, which carries round-off (−4.31e-21 mm, 6.5e-20 mm, as seen on the
    mid-plane), reads 0.000."""
    from types import SimpleNamespace

    from solver.run.resolution import ResolutionRules

    run = SimpleNamespace(cfg={"stop": {"arm_growth": 0.2}})
    text = ResolutionRules._nucleated_text(run, {"x": 2.41, "y": -4.31e-21, "size_x": 0.34, "size_y": 6.5e-20})
    assert "at (x, y) = (2.410, 0.000) mm (broken over 0.340 × 0.000 mm)" in text
