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
