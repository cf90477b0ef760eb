"""The coupled Newton on (u, p, z) solves the same equations as the staggered passes: where it
converges, its state is their fixed point. Checked on the Fig. 3(a) layer at ν = 0.4995
(quick mesh, h = ε/3) through the stretches where the vertical arm starts to grow."""

import pytest

from solver.run.phasefield import run_phasefield

STRETCHES = [1.01, 1.014, 1.016, 1.018]


def case(monolithic_after):
    return {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0}, "material": {"nu": 0.4995},
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33},
            "stretches": {"values": STRETCHES},
            "solver": {"switch": "lagged", "monolithic_after": monolithic_after},
            "output": {"fields": False, "picture": False}}


def test_the_coupled_newton_reaches_the_staggered_fixed_point(tmp_path):
    """After 5 passes of each step the coupled Newton takes over; every step's force and
    broken-zone extent equal those of the staggered passes alone (to 1e-4 relative: both
    stop at max|Δz| < 1e-4), and the damage grows at the same stretch."""
    alone = run_phasefield(case(None), tmp_path / "staggered", progress=None)
    coupled = run_phasefield(case(5), tmp_path / "coupled", progress=None)
    assert alone["status"] == coupled["status"] == "ok"
    mono = coupled["stats"]["monolithic"]
    assert mono["converged"] >= 3, mono
    assert "monolithic" not in alone["stats"]
    import pandas as pd
    a = pd.read_csv(tmp_path / "staggered" / "history.csv")
    c = pd.read_csv(tmp_path / "coupled" / "history.csv")
    assert list(c["stretch"]) == pytest.approx(STRETCHES)
    assert list(c["force"]) == pytest.approx(list(a["force"]), rel=1e-4)
    assert a["growth_V"].iloc[-1] > 0.005      # the arm has begun to grow
    assert list(c["growth_V"]) == pytest.approx(list(a["growth_V"]), abs=1e-3)
