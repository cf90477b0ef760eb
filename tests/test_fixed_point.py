"""Other ways of solving the same equations reach the same state as the default staggered
passes (l2 line search in the u Newton): the coupled Newton on (u, p, z), and the u Newton
with the cp line search. Checked on the Fig. 3(a) layer at ν = 0.4995 (quick mesh, h = ε/3)
through the stretches where the vertical arm starts to grow."""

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
    """After 5 passes of each step the coupled Newton takes over."""
    alone, history = staggered
    coupled = run_phasefield(case(monolithic_after=5), tmp_path, progress=None)
    assert coupled["status"] == "ok"
    mono = coupled["stats"]["monolithic"]
    assert mono["converged"] >= 3, mono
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
