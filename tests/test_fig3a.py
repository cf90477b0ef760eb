"""The paper's Fig. 3(a) finding, coarse (h = ε/3): with G_c/μ = 0.1 mm, D/H = 10 and a cross
pre-crack (a = 0.1 mm), the phase-field crack grows along the horizontal arm for ν = 0.25 and
along the vertical, load-parallel arm for ν = 0.4995. Cross-check with the J-integral: the arm
that grows is the one with the larger G at the stretch where growth is first seen, and that G
is of the order of G_c."""

import numpy as np
import pytest

from helpers import layer_domain
from solver.layer.jcurve import LayerJCurve
from solver.physics.materials import NeoHookean
from solver.run.phasefield import run_phasefield

GC = 0.1
STRETCHES = {0.25: [1.1, 1.2, 1.25, 1.28, 1.3, 1.31, 1.32, 1.33, 1.34, 1.35, 1.36],
             0.4995: [1.01, 1.014, 1.016, 1.018, 1.02, 1.022, 1.024, 1.026, 1.028, 1.03]}
GROWING_ARM = {0.25: "H", 0.4995: "V"}


def case(nu):
    return {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0}, "material": {"nu": nu},
            "fracture": {"Gc": GC, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33},
            "stretches": {"values": STRETCHES[nu]}, "stop": {"arm_growth": 0.02},
            "solver": {"switch": "lagged"}, "output": {"fields": False, "picture": False}}


def j_at(tmp, nu, lam):
    """(G^H, G^V) in N/mm of the pre-crack at stretch lam (coarse J-curve, h_tip = 0.005)."""
    geom, dom = layer_domain(tmp, crack="cross", D=10.0, H=1.0, a=0.1, h_tip=0.005)
    jc = LayerJCurve(geom, dom, NeoHookean(nu=nu), h_tip=0.005)
    rows, failure = jc.run(list(np.round(np.linspace(1.0, lam, 6)[1:], 6)))
    jc.destroy()
    assert failure is None, failure
    return rows[-1].G["H"].mean, rows[-1].G["V"].mean


@pytest.mark.parametrize("nu", [0.25, 0.4995])
def test_phase_field_grows_the_arm_the_paper_says(tmp_path, nu):
    """ν = 0.4995: the vertical arm grows stably and the run stops at 0.02 mm of growth. ν = 0.25:
    the horizontal arm runs unstably at λ = 1.33: it runs by 0.02 mm on the refined path in the
    step's staggered passes and then on into cells that do not resolve ε, and the run stops
    there and says so (the step is not converged: the first growth is known, its length is not)."""
    side = run_phasefield(case(nu), tmp_path / "pf", progress=None)
    assert side["status"] == "ok", side["reason"]
    if nu == 0.25:
        assert "the H arm had run by" in side["reason"] and "at fixed λ = 1.33" in side["reason"]
        assert "ran on into cells that do not resolve ε" in side["reason"]
        running = side["running_step"]
        assert running["stretch"] == pytest.approx(1.33) and running["running_arm"] == "H"
        assert running["growth_H"] >= 0.02 and running["growth_V"] == 0.0
        assert side["last_stretch"] == pytest.approx(1.32)      # the running step is not tabled
    else:
        assert side["reason"] == "an arm grew by 0.02 mm"
        assert side["running_step"] is None
    first = side["first_growth"]
    assert first["arm"] == GROWING_ARM[nu]
    gH, gV = j_at(tmp_path, nu, first["stretch"])
    G = {"H": gH, "V": gV}
    other = "V" if first["arm"] == "H" else "H"
    assert G[first["arm"]] > G[other]
    assert 0.5 * GC < G[first["arm"]] < 2.0 * GC
