"""J-curves reach λ = 2: Newton stops at the round-off floor of the state instead of demanding a
residual the arithmetic cannot deliver (`HyperelasticSolver._roundoff_floor`). The cross crack
at ν ∈ {0.25, 0.45, 0.4995} × D/H ∈ {5, 10, 20} × four tip meshes reaches λ = 2 (the fast
cases here, the whole matrix `slow`); G is unchanged where the previous convergence test
converged; the same holds on a mesh the project did not make (the general API); the crack
faces' smallest opening is that of the faces proper."""

import itertools
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from solver.run.jcurve import run_jcurve

GOLD = Path(__file__).resolve().parent / "gold"


def reach(tmp_path, nu, H, h_tip, stop=2.0, num=40):
    case = {"geometry": {"D": 10.0, "H": H, "crack": "cross", "a": 0.1, "h_tip": h_tip},
            "material": {"nu": nu}, "stretches": {"stop": stop, "num": num}}
    out = tmp_path / f"nu{nu}_H{H}_h{h_tip}"
    side = run_jcurve(case, out, progress=None)
    return side, pd.read_csv(out / "jcurve.csv")


@pytest.mark.parametrize("nu, H, h_tip", [(0.4995, 1.0, 0.0025), (0.45, 0.5, 0.0025), (0.25, 1.0, 0.005)])
def test_the_cross_crack_reaches_stretch_2(tmp_path, nu, H, h_tip):
    side, t = reach(tmp_path, nu, H, h_tip)
    assert side["status"] == "ok", side["reason"]
    assert t.stretch.iloc[-1] == pytest.approx(2.0)
    assert (np.diff(t.G_H) > 0).all() and (np.diff(t.G_V) > 0).all()
    assert (t.G_H_spread < 1e-2).all() and (t.G_V_spread < 1e-2).all()


def test_the_ratio_at_large_stretch_matches_the_independent_solution(tmp_path):
    """ν = 0.4995, D/H = 10: G^H/G^V = 0.869 at λ = 1.3, 0.937 at 1.5, 1.015 at 2 from an
    independent Taylor–Hood script (h_tip = 0.001 mm), within 0.5 %."""
    side, t = reach(tmp_path, 0.4995, 1.0, 0.0025)
    ratio = np.interp([1.3, 1.5, 2.0], t.stretch, t.G_ratio)
    assert ratio == pytest.approx([0.869, 0.937, 1.015], rel=5e-3)


def test_G_is_unchanged_where_the_previous_convergence_test_converged(tmp_path):
    """The quick J-curve of ν = 0.4995, D/H = 10 (40 steps to λ = 1.4): the previous test stopped
    at λ = 1.2 (tests/gold/previous_solver_quick_cross_nu0.4995_DH10.csv); up to there force
    and G agree to 0.05 %, and now the curve goes on to 1.4."""
    old = pd.read_csv(GOLD / "previous_solver_quick_cross_nu0.4995_DH10.csv")
    side, t = reach(tmp_path, 0.4995, 1.0, 0.0025, stop=1.4, num=40)
    assert side["status"] == "ok" and t.stretch.iloc[-1] == pytest.approx(1.4)
    new = t.iloc[: len(old)]
    assert new.stretch.values == pytest.approx(old.stretch.values)
    for col in ("force", "G_H", "G_V"):
        assert new[col].values == pytest.approx(old[col].values, rel=5e-4), col


def test_faces_open_or_overlap_and_the_tip_does_not_count(tmp_path):
    """The smallest face opening excludes the tip nodes (opening 0 by construction): it is
    positive for the nearly incompressible cross crack (both cracks open) and negative for
    the compressible one, whose vertical faces overlap near the crossing."""
    _, t = reach(tmp_path, 0.4995, 1.0, 0.005, stop=1.05, num=5)
    assert (t.min_face_gap > 0).all()
    _, t = reach(tmp_path, 0.25, 1.0, 0.005, stop=1.05, num=5)
    assert t.min_face_gap.iloc[-1] < 0


def test_a_mesh_the_project_did_not_make_reaches_large_stretch():
    """The general API on a dolfinx rectangle (uniform triangles, no tip grading): an edge crack
    as a released symmetry line in a nearly incompressible strip, pulled to twice its height.
    Newton converges at every step (the round-off floor is used where the residual of the
    first step is out of reach) and J grows monotonically."""
    from mpi4py import MPI
    from dolfinx import mesh

    from solver.fem.conditions import Dirichlet
    from solver.fem.domain import Domain
    from solver.fem.elasticity import HyperelasticSolver
    from solver.fem.jintegral import JIntegral
    from solver.layer.cracks import Tip
    from solver.physics.materials import NeoHookean

    L, Hs, a = 2.0, 1.0, 0.5
    msh = mesh.create_rectangle(MPI.COMM_WORLD, [[0.0, 0.0], [L, Hs]], [80, 40],
                                cell_type=mesh.CellType.triangle)
    marks = {"crack": lambda x: np.isclose(x[1], 0.0) & (x[0] <= a + 1e-9),
             "ligament": lambda x: np.isclose(x[1], 0.0) & (x[0] >= a - 1e-9),
             "left": lambda x: np.isclose(x[0], 0.0), "top": lambda x: np.isclose(x[1], Hs)}
    idx, val, names = [], [], {}
    for tag, (name, where) in enumerate(marks.items(), start=1):
        e = mesh.locate_entities_boundary(msh, 1, where)
        idx.append(e)
        val.append(np.full(len(e), tag, dtype=np.int32))
        names[name] = (1, tag)
    idx, first = np.unique(np.concatenate(idx), return_index=True)
    dom = Domain(msh, None, mesh.meshtags(msh, 1, idx.astype(np.int32), np.concatenate(val)[first]), names)
    s = HyperelasticSolver(dom, NeoHookean(mu=1.0, nu=0.4995), "mixed", dirichlet=[
        Dirichlet("ligament", 1), Dirichlet("left", 0), Dirichlet("top", 0), Dirichlet("top", 1, per_load=Hs)])
    J = JIntegral(s, [Tip("A", (a, 0.0), (1.0, 0.0), 2.0, 0.45)])
    values = []
    s.ramp(list(np.linspace(0.05, 1.0, 20)), lambda t, st: values.append(J.evaluate()["A"].mean))
    assert s.current_load == pytest.approx(1.0) and len(values) == 20
    assert (np.diff(values) > 0).all()
    J.destroy()
    s.destroy()


CASES = list(itertools.product([0.25, 0.45, 0.4995], [2.0, 1.0, 0.5], [0.005, 0.0025, 0.00125, 0.000625]))


@pytest.mark.slow
@pytest.mark.parametrize("nu, H, h_tip", CASES)
def test_every_cross_crack_reaches_stretch_2(tmp_path, nu, H, h_tip):
    side, t = reach(tmp_path, nu, H, h_tip)
    assert side["status"] == "ok", side["reason"]
    assert t.stretch.iloc[-1] == pytest.approx(2.0)


def test_a_tip_mesh_with_a_limit_point_is_replaced_by_a_finer_one(tmp_path):
    """ν = 0.49, D/H = 20 on h_tip = 0.00125 mm (40 steps) stops at λ = 1.425, where the
    Jacobian is nearly singular (below 1e-13 of its diagonal) with its mode at the horizontal
    tip: that tip mesh's limit point. The run solves the case again on 0.8 × h_tip and reaches λ = 2; where both meshes
    converge, G agrees to 0.1 % (the tip elements sit inside the J plateau)."""
    case = {"geometry": {"D": 10.0, "H": 0.5, "crack": "cross", "a": 0.1, "h_tip": 0.00125},
            "material": {"nu": 0.49}, "stretches": {"stop": 2.0, "num": 40}}
    given = run_jcurve({**case, "solver": {"tip_mesh_retries": 0}}, tmp_path / "given", progress=None)
    assert given["status"] == "failed" and "its mode largest at (0.09" in given["reason"]
    ratio = float(given["reason"].split("smallest |eigenvalue| is ")[1].split()[0])
    assert ratio < 1e-13
    assert given["last_stretch"] == pytest.approx(1.425)
    side = run_jcurve(case, tmp_path / "retried", progress=None)
    assert side["status"] == "ok", side["reason"]
    assert side["tip_mesh"]["h_tip"] == pytest.approx(0.001)
    assert [r["h_tip"] for r in side["tip_mesh"]["retries"]] == [0.00125]
    assert side["tip_mesh"]["retries"][0]["last_stretch"] == pytest.approx(1.425)
    assert "limit point at λ = 1.4250" in side["reason"]
    assert (tmp_path / "retried" / "mesh_tip1.msh").exists()
    old, new = (pd.read_csv(tmp_path / d / "jcurve.csv") for d in ("given", "retried"))
    assert new.stretch.iloc[-1] == pytest.approx(2.0) and len(new) == 40
    for col in ("force", "G_H", "G_V"):
        assert new[col].values[: len(old)] == pytest.approx(old[col].values, rel=1e-3), col


def test_only_a_nearly_singular_mode_at_a_tip_counts_as_a_tip_mesh_limit_point():
    """The retry's rule (no solve needed): a nearly singular Jacobian (below 1e-13 of its
    diagonal) whose mode lies within the h_tip plateau of a tip; a failure after retries names
    every tip mesh that stopped."""
    from types import SimpleNamespace

    from solver.errors import SolveError
    from solver.fem.diagnosis import Evidence
    from solver.layer.geometry import LayerGeometry
    from solver.run.jcurve import JCurveRun

    geom = LayerGeometry(h_tip=0.001)          # plateau 10 h_tip = 0.01 mm; tips at (0.1, 0), (0, 0.1)
    run = SimpleNamespace(geometry=geom, case=SimpleNamespace(tips=geom.tips()))

    def limit(ratio, at):
        err = SolveError("Newton did not converge", 0.4, Evidence(0.01, at, ratio, at))
        return JCurveRun._tip_mesh_limit(run, err)

    assert limit(5.6e-16, (0.0988, 0.0)) and limit(1e-17, (0.0, 0.105))
    assert not limit(1e-10, (0.0988, 0.0))            # not singular: a hard step, not a limit point
    assert not limit(1e-17, (0.5, 0.3))               # singular away from the tips
    assert not JCurveRun._tip_mesh_limit(run, SolveError("z solve did not converge", 0.4))
    run.attempts = [{"h_tip": 0.00125, "last_stretch": 1.4375, "reason": "…"}]
    reason = JCurveRun.failure_reason(run, SolveError("Newton did not converge", 0.4))
    assert reason == ("Newton did not converge (on h_tip = 0.001 mm; the coarser tip meshes stopped "
                      "too: h_tip = 0.00125 mm at λ = 1.4375)")
