"""Tests of solver.fem.transfer: fields carried between two meshes of the same layer (what a
phase-field run refined where its crack went goes on from)."""

import numpy as np
import pytest

import dolfinx.fem as fem

from helpers import layer_domain
from solver.fem import compat as C
from solver.fem import transfer


def test_taylor_hood_state_is_carried_exactly_between_meshes(tmp_path):
    """A quadratic displacement and a linear pressure lie in P2/P1 on any mesh, so carrying
    them from a coarse to a finer mesh of the same quarter layer (a mixed space, through its
    collapsed sub-spaces) reproduces them at every dof of the new mesh, up to the hair by which a
    node is moved into its cell (NUDGE: measured 5e-8 of the largest value; asserted 1e-6)."""
    _, coarse = layer_domain(tmp_path, crack="cross", a=0.2, h_tip=0.03)
    _, fine = layer_domain(tmp_path, crack="cross", a=0.2, h_tip=0.02)

    def u_exact(x):
        return np.vstack([0.3 * x[0] ** 2 - 0.1 * x[0] * x[1], 0.2 * x[1] ** 2 + 0.05 * x[0]])

    def p_exact(x):
        return 0.7 - 0.4 * x[0] + 1.1 * x[1]

    u_old = fem.Function(C.functionspace(coarse.mesh, "Lagrange", 2, (2,)))
    u_old.interpolate(u_exact)
    p_old = fem.Function(C.functionspace(coarse.mesh, "Lagrange", 1))
    p_old.interpolate(p_exact)
    W = C.mixed_functionspace(fine.mesh, [("Lagrange", 2, (2,)), ("Lagrange", 1, None)])
    w = fem.Function(W)
    assert transfer.carry(u_old, w, *W.sub(0).collapse()) == 0
    assert transfer.carry(p_old, w, *W.sub(1).collapse()) == 0
    for i, exact in enumerate((u_exact, p_exact)):
        got = w.sub(i).collapse()
        want = fem.Function(got.function_space)
        want.interpolate(exact)
        assert np.abs(got.x.array - want.x.array).max() < 1e-6 * np.abs(want.x.array).max()


def test_a_node_on_a_slit_face_takes_its_own_side(tmp_path):
    """The half model's horizontal arm is a real slit (x ∈ [0, a], y = yc): its two faces share
    node coordinates but not cells. A field that jumps across it, f = ±(a − x) above and below,
    carried to a finer mesh gives each face its own side's value (to 1e-6), not the other's."""
    a = 0.1
    geom, coarse = layer_domain(tmp_path, crack="cross-near-plate", a=a, d=0.5, h_tip=a / 7)
    _, fine = layer_domain(tmp_path, crack="cross-near-plate", a=a, d=0.5, h_tip=a / 10)
    yc = geom.yc
    V = C.functionspace(coarse.mesh, "Lagrange", 1)
    X = V.tabulate_dof_coordinates()
    cells = C.cell_dofs(V)
    on_line = np.abs(X[:, 1] - yc) < 1e-12      # (the coordinates carry round-off under MPI)
    side = np.where(on_line, 0.0, np.sign(X[:, 1] - yc))
    above = X[cells, 1].mean(axis=1) > yc       # a node on the slit: the side of its cells
    for c in np.flatnonzero(on_line[cells].any(axis=1)):
        dofs = cells[c][on_line[cells[c]]]
        side[dofs] = 1.0 if above[c] else -1.0
    f = fem.Function(V)
    f.x.array[:] = side * np.maximum(0.0, a - X[:, 0])
    g = fem.Function(C.functionspace(fine.mesh, "Lagrange", 1))
    assert transfer.carry(f, g) == 0
    Xg = g.function_space.tabulate_dof_coordinates()
    for name, sign in (("crack_h_upper", 1.0), ("crack_h_lower", -1.0)):
        dofs = fem.locate_dofs_topological(g.function_space, 1, fine.facets(name))
        assert fine.mesh.comm.allreduce(len(dofs)) > 8      # (over the ranks under MPI)
        want = sign * np.maximum(0.0, a - Xg[dofs, 0])
        assert g.x.array[dofs] == pytest.approx(want, abs=1e-6), name
