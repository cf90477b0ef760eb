"""Phase-field case validation: every bad key or value is named; the refined paths reach past
the growth a run waits for."""

import numpy as np
import pytest

from solver.errors import InputError
from solver.cases.phasefield import resolve_phasefield

SHORT = {"geometry": {"crack": "cross", "a": 0.1, "D": 4.0, "H": 1.0},
         "material": {"nu": 0.45},
         "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.025, "h_over_eps": 0.25},
         "stretches": {"values": [1.005, 1.01]}}


@pytest.mark.parametrize("change, key", [
    ({"fracture": {"sigma_hs": 0.3}}, "fracture.sigma_hs"),   # 3σ_hs > σ_ts violated
    ({"fracture": {"eps": 0.2}}, "fracture.eps"),             # ε >= a
    ({"fracture": {"eta": 0.0}}, "fracture.eta"),
    ({"fracture": {"h_over_eps": 0.5}}, "fracture.h_over_eps"),   # h does not resolve ε
    ({"fracture": {"toughness": 1}}, "fracture.toughness"),
    ({"geometry": {"crack": "none"}}, "geometry.refine"),      # no pre-crack: say where to refine
    ({"geometry": {"crack": "none", "refine": [[0, 0, 1]]}}, "geometry.refine"),
    ({"fracture": {"volumetric": "compression"}}, "fracture.volumetric"),
    ({"solver": {"max_newton": 2.5}}, "solver.max_newton"),
    ({"kinematics": "plane-stress"}, "kinematics"),
    ({"fracture": {"sigma_hs_scatter": {"amplitude": 1.5}}}, "fracture.sigma_hs_scatter.amplitude"),
    ({"fracture": {"sigma_hs_scatter": {"size": 0.1}}}, "fracture.sigma_hs_scatter"),
    ({"kinematics": "axisymmetric"}, "geometry.crack"),        # the cross's V arm is on the axis
    ({"solver": {"tol_z": -1e-4}}, "solver.tol_z"),
    ({"solver": {"refine_passes": 6}}, "solver.refine_passes"),
    ({"solver": {"refine_passes": 1.5}}, "solver.refine_passes"),
    ({"solver": {"monolithic_after": 0}}, "solver.monolithic_after"),
    ({"solver": {"time_limit": 0}}, "solver.time_limit"),
    ({"geometry": {"precrack": "slit"}}, "geometry.precrack"),
    ({"geometry": {"precrack": "band", "crack": "cross-near-plate", "d": 0.3}}, "geometry.precrack"),
    ({"geometry": {"precrack": "profiled", "crack": "none", "refine": [[0, 0, 1, 0]]}}, "geometry.precrack"),
    ({"fracture": {"nucleation": "mohr-coulomb"}}, "fracture.nucleation"),
    ({"stop": {"arm_growth": 0.2}, "geometry": {"path_length": 0.2}}, "geometry.path_length"),
    ({"stop": {"arm_growth": -0.1}}, "stop.arm_growth"),
    ({"stop": {"force_drop": 1.0}}, "stop.force_drop"),
    ({"stop": {"force_drop": 0}}, "stop.force_drop"),
    ({"fracture": {"nucleation": "none", "sigma_hs_scatter": {}}}, "fracture.sigma_hs_scatter"),
    ({"solver": {"hold_broken": "yes"}}, "solver.hold_broken"),
    ({"solver": {"linesearch": "basic"}}, "solver.linesearch"),
    ({"solver": {"predictor": "tangent"}}, "solver.predictor"),
    ({"solver": {"reuse_jacobian": "yes"}}, "solver.reuse_jacobian"),
    ({"solver": {"u_rtol_passes": 0.5}}, "solver.u_rtol_passes"),
    ({"solver": {"u_rtol_passes": 0}}, "solver.u_rtol_passes"),
    ({"solver": {"pass_newton": 2.5}}, "solver.pass_newton"),
    ({"solver": {"pass_newton": 0}}, "solver.pass_newton"),
    ({"solver": {"damage_control": 0}}, "solver.damage_control"),
    ({"solver": {"damage_control": "auto"}}, "solver.damage_control"),
    ({"solver": {"damage_control_after": 2.5}}, "solver.damage_control_after"),
    ({"solver": {"max_path_steps": 0}}, "solver.max_path_steps"),
    ({"solver": {"damage_control": 0.05, "max_passes": 30}}, "solver.damage_control_after"),
    ({"solver": {"refine_below": 0.01}}, "solver.refine_below"),
    ({"solver": {"refine_below": 1.0}}, "solver.refine_below"),
    ({"fracture": {"eta_kappa": "match"}}, "fracture.eta_kappa"),
    ({"fracture": {"eta_kappa": 0.0}}, "fracture.eta_kappa"),
])
def test_bad_phasefield_input(change, key):
    case = {**SHORT, **{k: {**SHORT.get(k, {}), **v} if isinstance(v, dict) else v
                        for k, v in change.items()}}
    with pytest.raises(InputError, match=key):
        resolve_phasefield(case)


def test_refined_path_reaches_past_the_awaited_growth():
    """The refined growth paths are 2a long, or arm_growth + 5ε when the run waits for a longer
    growth (the damage zone ahead of the tip must stay on the mesh that resolves ε)."""
    from solver.cases.phasefield import default_path_length, layer_geometry, resolve_phasefield

    cfg = resolve_phasefield({**SHORT, "geometry": {"crack": "cross", "a": 0.1, "D": 4.0, "H": 1.0},
                              "fracture": {"eps": 0.02}, "stop": {"arm_growth": 0.2}})
    assert default_path_length(cfg) == pytest.approx(0.3)
    paths = layer_geometry(cfg).refine_paths
    assert max(np.hypot(x1 - x0, y1 - y0) for x0, y0, x1, y1, _ in paths) == pytest.approx(0.3, rel=1e-3)
    cfg["stop"]["arm_growth"] = 0.05
    assert default_path_length(cfg) == pytest.approx(0.2)


def test_matched_residual_bulk_stiffness():
    """eta_kappa: matched gives η_κ = ημ/κ (broken material keeps η times the moduli of a
    ν = 1/4 solid): 1e-3·μ/κ with κ = 2μν/(1 − 2ν) = 999 μ at ν = 0.4995; null keeps η_κ = η."""
    from solver.physics.fracture import PhaseFieldModel
    from solver.physics.materials import NeoHookean

    mat = NeoHookean(mu=2.0, nu=0.4995)
    assert mat.kappa == pytest.approx(999.0 * 2.0)
    model = PhaseFieldModel(mat, None, eta=1e-3, eta_kappa="matched")
    assert model.eta_k == pytest.approx(1e-3 / 999.0, rel=1e-12)
    assert PhaseFieldModel(mat, None, eta=1e-3).eta_k == 1e-3
    cfg = resolve_phasefield({**SHORT, "fracture": {**SHORT["fracture"], "eta_kappa": "matched"}})
    assert cfg["fracture"]["eta_kappa"] == "matched"
