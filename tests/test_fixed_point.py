"""Other ways of solving the same equations reach the same state as the default staggered
passes (l2 line search in the u Newton, started from the last converged u): the coupled
Newton on (u, p, z), the u Newton with the cp line search, the u Newton started from the
secant predictor, and the u Newton with a fresh Jacobian in every iteration. Checked on the
Fig. 3(a) layer at ν = 0.4995 (quick mesh, h = ε/3) through the stretches where the vertical
arm starts to grow."""

import numpy as np
import pandas as pd
import pytest

from solver.run.phasefield import run_phasefield

STRETCHES = [1.01, 1.014, 1.016, 1.018]


def case(**solver):
    return {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0}, "material": {"nu": 0.4995},
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33},
            "stretches": {"values": STRETCHES},
            "solver": {"switch": "lagged", **solver},
            "output": {"fields": False, "picture": False}}


@pytest.fixture(scope="module")
def staggered(tmp_path_factory):
    out = tmp_path_factory.mktemp("staggered")
    sidecar = run_phasefield(case(), out, progress=None)
    assert sidecar["status"] == "ok"
    history = pd.read_csv(out / "history.csv")
    assert history["growth_V"].iloc[-1] > 0.005      # the arm has begun to grow
    return sidecar, history


def same_states(history, staggered):
    """Every step's force and broken-zone extent equal those of the staggered passes (to 1e-4
    relative: both stop at max|Δz| < 1e-4); the damage grows at the same stretch."""
    assert list(history["stretch"]) == pytest.approx(STRETCHES)
    assert list(history["force"]) == pytest.approx(list(staggered["force"]), rel=1e-4)
    assert list(history["growth_V"]) == pytest.approx(list(staggered["growth_V"]), abs=1e-3)


def test_the_coupled_newton_reaches_the_staggered_fixed_point(staggered, tmp_path):
    """After 5 passes of each step the coupled Newton takes over. With full Newton steps it
    converges in a few iterations (measured 17 for 3 solves; a backtracking search on |F| took
    35 for the same 3)."""
    alone, history = staggered
    coupled = run_phasefield(case(monolithic_after=5), tmp_path, progress=None)
    assert coupled["status"] == "ok"
    mono = coupled["stats"]["monolithic"]
    assert mono["converged"] >= 3, mono
    assert mono["iterations"] <= 8 * mono["converged"], mono
    assert "monolithic" not in alone["stats"]
    same_states(pd.read_csv(tmp_path / "history.csv"), history)


def test_the_cp_line_search_reaches_the_same_states(staggered, tmp_path):
    """`solver.linesearch: cp` changes how the u Newton steps, not what it solves; the run
    records the line search it used."""
    alone, history = staggered
    cp = run_phasefield(case(linesearch="cp"), tmp_path, progress=None)
    assert cp["status"] == "ok"
    assert (cp["parameters"]["solver"]["linesearch"], alone["parameters"]["solver"]["linesearch"]) == ("cp", "l2")
    same_states(pd.read_csv(tmp_path / "history.csv"), history)


def test_the_secant_predictor_reaches_the_same_states(staggered, tmp_path):
    """`solver.predictor` changes where the u Newton starts at a new stretch, not the fixed
    point the passes converge to; the default starts from the last converged u."""
    alone, history = staggered
    secant = run_phasefield(case(predictor="secant"), tmp_path, progress=None)
    assert secant["status"] == "ok"
    assert (secant["parameters"]["solver"]["predictor"],
            alone["parameters"]["solver"]["predictor"]) == ("secant", "none")
    same_states(pd.read_csv(tmp_path / "history.csv"), history)


def test_a_fresh_jacobian_in_every_iteration_reaches_the_same_states(staggered, tmp_path):
    """The default u Newton keeps its factored Jacobian while |F| falls tenfold per iteration
    (`solver.reuse_jacobian`); assembling and factoring it afresh in every iteration reaches the
    same states, with at least a fifth more factorizations (measured: 1 553 against 1 055 on
    this layer to a growth of a)."""
    alone, history = staggered
    fresh = run_phasefield(case(reuse_jacobian=False), tmp_path, progress=None)
    assert fresh["status"] == "ok"
    assert (fresh["parameters"]["solver"]["reuse_jacobian"],
            alone["parameters"]["solver"]["reuse_jacobian"]) == (False, True)
    same_states(pd.read_csv(tmp_path / "history.csv"), history)
    assert fresh["stats"]["jacobians"] > 1.2 * alone["stats"]["jacobians"], (fresh["stats"], alone["stats"])


def test_a_coupled_attempt_restores_what_it_fails_and_hands_on_what_it_solves():
    """A coupled Newton that fails leaves u, z and z_u (the z that u is in equilibrium with)
    exactly as they were; one that converges leaves a state that the next u solve accepts
    without an iteration (its u, not the u of the pass before it, is the next start)."""
    from helpers import rectangle_domain
    from test_phasefield import BAR_BCS, MODEL, plane_strain_onset
    from solver.fem.phasefield import PhaseFieldSolver

    lam_c = plane_strain_onset()
    pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=25, ny=5), MODEL, BAR_BCS,
                          monolithic_after=1000)
    pf.ramp([0.5 * (lam_c - 1.0), 0.9 * (lam_c - 1.0)])
    target = 1.04 * lam_c - 1.0
    pf._upper_bound()
    pf._solve_u(target)
    pf._solve_z()          # z has moved on from the z that u is in equilibrium with
    before = [f.x.array.copy() for f in (pf.elastic.w, pf.z, pf.z_u)]
    assert np.abs(before[1] - before[2]).max() > 1e-3
    pf.monolithic.max_iterations = 1
    assert pf.monolithic.solve() is None
    for f, b in zip((pf.elastic.w, pf.z, pf.z_u), before):
        assert np.array_equal(f.x.array, b)
    pf.monolithic.max_iterations = 60
    assert pf.monolithic.solve() is not None
    assert pf.elastic.solve(target) == 0
    pf.destroy()


def test_a_small_newton_budget_after_a_z_update_reaches_the_same_states(staggered, tmp_path):
    """`solver.pass_newton` halves a z update that the u Newton has not followed in that many
    iterations (the last halving gets the full budget), instead of letting Newton run on to
    `max_newton`: in the slow passes of a growing arm most such solves failed after all 50
    (phasefield.md). With a budget of 8, which some z updates of this run exceed, the passes
    halve more often and reach the same states."""
    alone, history = staggered
    capped = run_phasefield(case(pass_newton=8), tmp_path, progress=None)
    assert capped["status"] == "ok"
    assert (capped["parameters"]["solver"]["pass_newton"], alone["parameters"]["solver"]["pass_newton"]) == (8, None)
    same_states(pd.read_csv(tmp_path / "history.csv"), history)
    assert capped["stats"]["z_halvings"] >= alone["stats"]["z_halvings"] + 5, (capped["stats"], alone["stats"])


def test_loose_u_solves_while_z_changes_much_reach_the_same_states(staggered, tmp_path):
    """`solver.u_rtol_passes: 1e-3` solves u only to that relative |F| in the passes after one
    that changed z by 10 tol_z or more; a step converges only on a pass with an exact u solve,
    so it reaches the states of the exact passes (the default), with fewer u Newton
    iterations."""
    exact, history = staggered
    loose = run_phasefield(case(u_rtol_passes=1e-3), tmp_path, progress=None)
    assert loose["status"] == "ok"
    assert (loose["parameters"]["solver"]["u_rtol_passes"], exact["parameters"]["solver"]["u_rtol_passes"]) == (1e-3, None)
    same_states(pd.read_csv(tmp_path / "history.csv"), history)
    assert loose["stats"]["u_newton"] < exact["stats"]["u_newton"], (loose["stats"], exact["stats"])
