"""Stress tests of numerical stability: extreme ν, stretches up to element inversion, short and
long cracks, narrow and wide layers, stiff power laws, tiny and huge load steps, tight and
loose tolerances. Each case must give a converged result consistent with its neighbours or a
clear, recorded failure: never NaN in a table, never a hang (every run has a time limit).
The slowest are marked `slow` (run with `-m slow`)."""

import math

import numpy as np
import pandas as pd
import pytest

from solver.run.jcurve import run_jcurve
from solver.run.phasefield import run_phasefield

LIMIT = 300.0     # s, time limit of every run here


def jc(tmp_path, name, geometry=None, material=None, stretches=None, solver=None):
    case = {"geometry": {"D": 10.0, "H": 1.0, "crack": "cross", "a": 0.1, "h_tip": 0.005, **(geometry or {})},
            "material": {"nu": 0.4995, **(material or {})},
            "stretches": {"stop": 1.05, "num": 10, **(stretches or {})},
            "solver": {"time_limit": LIMIT, **(solver or {})}}
    side = run_jcurve(case, tmp_path / name, progress=None)
    table = pd.read_csv(tmp_path / name / "jcurve.csv")
    assert np.isfinite(table.to_numpy(dtype=float)).all(), f"{name}: non-finite values in the table"
    if side["status"] != "ok":
        assert side["reason"] and math.isfinite(side["last_stretch"])
    return side, table


def test_nu_up_to_0_49999_converges_to_the_incompressible_limit(tmp_path):
    G = {}
    for nu in (0.4995, 0.4999, 0.49999):
        side, t = jc(tmp_path, f"nu{nu}", material={"nu": nu})
        assert side["status"] == "ok", side["reason"]
        assert t.newton_iterations.max() <= 8            # no struggle even at κ = 5e4 μ
        G[nu] = t.G_V.iloc[-1]
    # the mixed formulation does not lock: G settles as ν → 1/2. The confined layer feels κ
    # through κH²/(μD²) (10, 50, 500 here), so the last step still moves G by about 1 %
    d1, d2 = abs(G[0.4999] - G[0.4995]), abs(G[0.49999] - G[0.4999])
    assert d2 < 0.5 * d1
    assert G[0.49999] == pytest.approx(G[0.4999], rel=0.02)


def test_stretching_until_the_tip_elements_bifurcate_ends_with_a_clear_status(tmp_path):
    """At ν = 0.4995 the near-tip det F → 0 (docs/findings.md, "Near-tip compression").
    Stretched on past λ = 2 on a coarse tip mesh, the tip elements lose stability: without the
    finer tip meshes of the retry, the run stops with status failed and says where (smallest
    det F, the Jacobian singular to machine precision, its mode at the horizontal tip); the rows
    before stay."""
    side, t = jc(tmp_path, "far", stretches={"stop": 3.0, "num": 40}, solver={"tip_mesh_retries": 0})
    assert side["status"] == "failed"
    reason = side["reason"]
    assert "Newton did not converge" in reason and "smallest det F" in reason and "bifurcates" in reason, reason
    assert 2.0 <= side["last_stretch"] < 3.0 and t.stretch.iloc[-1] == pytest.approx(side["last_stretch"])
    mode = [float(v) for v in reason.split("its mode largest at (")[1].split(")")[0].split(",")]
    assert mode == pytest.approx([0.1, 0.0], abs=0.01)     # at the tip of the horizontal arm


def test_short_cracks_down_to_a_over_H_0_01_scale_like_LEFM(tmp_path):
    """a/H = 0.01 and 0.02 (tip mesh a/25): G ∝ (λ − 1)² at small strain and, for cracks this
    short in the layer's nearly uniform centre field, G ∝ a (within 10 %)."""
    G = {}
    for a in (0.01, 0.02):
        side, t = jc(tmp_path, f"a{a}", geometry={"a": a, "h_tip": a / 25},
                     stretches={"values": [1.001, 1.002, 1.005]})
        assert side["status"] == "ok", side["reason"]
        assert t.G_V.iloc[1] / t.G_V.iloc[0] == pytest.approx(4.0, rel=0.05)
        G[a] = t.G_V.iloc[0]
    assert G[0.02] / G[0.01] == pytest.approx(2.0, rel=0.1)


@pytest.mark.parametrize("crack", ["vertical", "horizontal"])
def test_long_cracks_up_to_a_over_H_0_4(tmp_path, crack):
    side, t = jc(tmp_path, f"a04{crack}", geometry={"a": 0.4, "crack": crack},
                 stretches={"values": [1.001, 1.002, 1.02, 1.05]})
    assert side["status"] == "ok", side["reason"]
    g = t.G_V if crack == "vertical" else t.G_H
    assert g.iloc[1] / g.iloc[0] == pytest.approx(4.0, rel=0.05)
    assert (np.diff(g) > 0).all()


def test_aspect_ratio_from_2_to_40_stiffens_the_layer(tmp_path):
    """Confinement: the mean stress F/D at λ = 1.01 grows with D/H (for a nearly incompressible
    thin layer roughly as (D/H)²)."""
    mean_stress = {}
    for D in (2.0, 10.0, 40.0):
        side, t = jc(tmp_path, f"D{D}", geometry={"D": D}, stretches={"stop": 1.01, "num": 4})
        assert side["status"] == "ok", side["reason"]
        mean_stress[D] = t.force.iloc[-1] / D
    assert mean_stress[2.0] < mean_stress[10.0] < mean_stress[40.0]
    assert mean_stress[40.0] / mean_stress[10.0] > 4.0


@pytest.mark.parametrize("alpha", [2.0, 8.0])
def test_power_law_up_to_alpha_8(tmp_path, alpha):
    """α stiffens the response at finite stretch: larger force and G than neo-Hookean (α = 1).
    At small strain the I1 power law is a neo-Hookean solid with the initial shear modulus μ
    but the first Lamé constant κ + 2μ(α − 1)/3 (I1 − 3 ≈ 2 tr ε is not isochoric; README:
    "Known limitations"): the force at λ = 1.002 matches that neo-Hookean to 1 %."""
    mu, nu = 1.0, 0.45
    lam_eff = 2 * mu * nu / (1 - 2 * nu) + 2 * mu * (alpha - 1) / 3
    nu_eff = lam_eff / (2 * (lam_eff + mu))
    lams = {"values": [1.002, 1.1, 1.2, 1.3]}
    base_side, base = jc(tmp_path, "nh", material={"nu": nu}, stretches=lams)
    eq_side, eq = jc(tmp_path, "nh_eq", material={"nu": nu_eff}, stretches={"values": [1.002]})
    side, t = jc(tmp_path, f"al{alpha}", material={"nu": nu, "law": "power-law-i1", "alpha": alpha},
                 stretches=lams)
    assert base_side["status"] == "ok" and side["status"] == "ok", side["reason"]
    assert t.force.iloc[0] == pytest.approx(eq.force.iloc[0], rel=0.01)
    assert t.force.iloc[-1] > 1.05 * base.force.iloc[-1]
    assert t.G_H.iloc[-1] > base.G_H.iloc[-1]


def test_one_huge_load_step_gives_the_same_state_as_many_small_ones(tmp_path):
    """Hyperelastic equilibrium does not depend on the load path: one step to λ = 1.05 (cut
    back automatically as needed) and 100 steps give the same G to 1e-6."""
    one_side, one = jc(tmp_path, "one", stretches={"stop": 1.05, "num": 1})
    many_side, many = jc(tmp_path, "many", stretches={"stop": 1.05, "num": 100})
    assert one_side["status"] == many_side["status"] == "ok"
    for c in ("force", "G_H", "G_V"):
        assert one[c].iloc[-1] == pytest.approx(many[c].iloc[-1], rel=1e-6)


def test_tight_and_loose_tolerances(tmp_path):
    ref_side, ref = jc(tmp_path, "ref")
    loose_side, loose = jc(tmp_path, "loose", solver={"rtol": 1e-5, "atol": 1e-8})
    tight_side, tight = jc(tmp_path, "tight", solver={"rtol": 1e-13, "atol": 1e-13})
    for side in (ref_side, loose_side, tight_side):
        assert side["status"] in ("ok", "failed")
        if side["status"] == "failed":       # unreachable tolerance: said so, not hung
            assert "did not converge" in side["reason"]
    assert loose_side["status"] == "ok" and ref_side["status"] == "ok"
    assert loose.G_V.iloc[-1] == pytest.approx(ref.G_V.iloc[-1], rel=1e-4)
    assert loose.newton_iterations.sum() <= ref.newton_iterations.sum()
    if tight_side["status"] == "ok":
        assert tight.G_V.iloc[-1] == pytest.approx(ref.G_V.iloc[-1], rel=1e-8)


@pytest.mark.slow
def test_phase_field_huge_step_converges_or_fails_cleanly(tmp_path):
    """One load step from λ = 1 past the onset of growth (ν = 0.4995): the run either follows
    the crack (cut-backs) or ends with status and reason within its time limit."""
    case = {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0}, "material": {"nu": 0.4995},
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33},
            "stretches": {"values": [1.022]}, "solver": {"time_limit": 240},
            "output": {"fields": False, "picture": False}}
    side = run_phasefield(case, tmp_path / "pf", progress=None)
    hist = pd.read_csv(tmp_path / "pf" / "history.csv")
    assert side["status"] in ("ok", "failed", "timeout")
    assert side["wall_time"] < 240 + 120
    if side["status"] == "ok":
        assert side["first_growth"]["arm"] == "V"      # as with small steps (test_fig3a)
        assert np.isfinite(hist.drop(columns=["leading_arm"]).to_numpy(dtype=float)).all()
    else:
        assert side["reason"]
