"""Homogeneous states have exact solutions: the solver, the reaction and the materials must hit them."""

import numpy as np
import pytest
from scipy.optimize import brentq

from helpers import rectangle_domain
from solver.fem.conditions import Dirichlet, Traction
from solver.fem.elasticity import HyperelasticSolver
from solver.errors import InputError
from solver.physics.materials import NeoHookean, PowerLawI1, make_material


def uniaxial_plane_strain_stress(mat, lam):
    """Nominal stress P22 of plane-strain uniaxial tension (P11 = 0) from the 1-D energy."""
    mu, k, a = mat.mu, mat.kappa, getattr(mat, "alpha", 1.0)

    def dpsi(I1):   # d𝒲/dI1
        return 0.5 * mu * (I1 / 3.0) ** (a - 1.0)

    def P(l1, l2):
        I1, J = l1 ** 2 + l2 ** 2 + 1.0, l1 * l2
        return (2 * dpsi(I1) * l1 - mu / l1 + k * (J - 1) * l2,
                2 * dpsi(I1) * l2 - mu / l2 + k * (J - 1) * l1)

    l1 = brentq(lambda l1: P(l1, lam)[0], 0.1, 3.0)
    return P(l1, lam)[1]


def test_linear_law_uniaxial_plane_strain():
    """Small-strain law: plane-strain uniaxial stress E/(1 − ν²)·ε, with the lateral strain
    −ν/(1 − ν)·ε, to 1e-9 (mixed u–p at ν = 0.4995)."""
    mat = make_material("linear", mu=0.05, nu=0.4995)
    dom = rectangle_domain(L=2.0, H=1.0)
    s = HyperelasticSolver(dom, mat, "mixed",
                           [Dirichlet("left", 0), Dirichlet("bottom", 1), Dirichlet("top", 1, per_load=1.0)])
    s.solve(0.01)
    E, nu = mat.youngs_modulus, mat.nu
    assert s.reaction("top", 1) == pytest.approx(2.0 * E / (1 - nu ** 2) * 0.01, rel=1e-9)
    u = s.displacement().x.array.reshape(-1, 2)
    assert u[:, 0].min() == pytest.approx(-2.0 * nu / (1 - nu) * 0.01, rel=1e-9)
    s.destroy()


@pytest.mark.parametrize("formulation", ["mixed", "p1", "p2"])
@pytest.mark.parametrize("mat", [NeoHookean(mu=1.0, nu=0.4995), PowerLawI1(mu=0.5, nu=0.3, alpha=4.0)],
                         ids=["nh-0.4995", "powerlaw-a4"])
def test_uniaxial_plane_strain_reaction(formulation, mat):
    """Reaction on the top (per unit depth) = P22·L to 1e-8 relative, for λ up to 1.5."""
    dom = rectangle_domain(L=2.0, H=1.0)
    s = HyperelasticSolver(dom, mat, formulation,
                           [Dirichlet("left", 0), Dirichlet("bottom", 1), Dirichlet("top", 1, per_load=1.0)])
    got = []
    s.ramp([0.05, 0.2, 0.5], lambda t, st: got.append((1 + t, s.reaction("top", 1))))
    for lam, force in got:
        assert force == pytest.approx(2.0 * uniaxial_plane_strain_stress(mat, lam), rel=1e-8)
    s.destroy()


def test_dead_traction_matches_displacement_control():
    """A nominal traction P22 gives the stretch that produced it (Neumann path, NH)."""
    mat = NeoHookean(mu=1.0, nu=0.3)
    lam = 1.1
    P22 = uniaxial_plane_strain_stress(mat, lam)
    dom = rectangle_domain(L=1.0, H=1.0, nx=4, ny=4)
    s = HyperelasticSolver(dom, mat, "p2", [Dirichlet("left", 0), Dirichlet("bottom", 1)],
                           tractions=[Traction("top", (0.0, P22))])
    s.ramp([0.5, 1.0])
    from solver.fem import compat as C
    uy = C.eval_at_points(s.displacement(), [[0.5, 1.0, 0.0]])[0, 1]
    assert uy == pytest.approx(lam - 1.0, rel=1e-8)
    s.destroy()


def test_kappa_is_first_lame_constant():
    """ν = κ/(2(μ+κ)) with κ the first Lamé constant: 0.4995 gives κ = 999 μ."""
    m = NeoHookean(mu=2.0, nu=0.4995)
    assert m.kappa == pytest.approx(999 * 2.0, rel=1e-12)
    assert m.kappa / (2 * (m.mu + m.kappa)) == pytest.approx(0.4995, rel=1e-14)


@pytest.mark.parametrize("kwargs, key", [({"nu": 0.5}, "nu"), ({"nu": -1.0}, "nu"), ({"mu": 0.0}, "mu"),
                                         ({"law": "ogden3"}, "material.law"),
                                         ({"law": "neo-hookean", "alpha": 4.0}, "material.alpha")])
def test_bad_material(kwargs, key):
    with pytest.raises(InputError, match=key):
        make_material(**kwargs)


def test_unknown_boundary_named():
    dom = rectangle_domain()
    with pytest.raises(InputError, match="boundary.*'lid'"):
        HyperelasticSolver(dom, NeoHookean(), "p1", [Dirichlet("lid", 0)])


def test_failed_step_is_reported_and_state_kept():
    """An impossible load (compressing to zero thickness) fails with a reason; the solver keeps
    the last converged state and load."""
    dom = rectangle_domain(L=1.0, H=1.0, nx=2, ny=2)
    s = HyperelasticSolver(dom, NeoHookean(nu=0.3), "p1",
                           [Dirichlet("left", 0), Dirichlet("bottom", 1), Dirichlet("top", 1, per_load=1.0)],
                           max_iterations=8)
    s.ramp([-0.5])
    from solver.errors import SolveError
    with pytest.raises(SolveError) as err:
        s.ramp([-1.2], max_cutbacks=2)
    assert err.value.last_load == pytest.approx(s.current_load)
    assert s.current_load > -1.0
    # the displacement-only space is diagnosed too: det F of the crushed layer is far below 1
    J = float(err.value.reason.split("smallest det F is ")[1].split()[0])
    assert 0 < J < 0.1, err.value.reason
    assert np.isfinite(s.reaction("top", 1))


def test_newton_that_stops_improving_gives_up_early():
    """The convergence test declares divergence after STALL_ITERATIONS iterations without a new
    smallest |F| (instead of running on to max_it), and keeps iterating while |F| falls."""
    from petsc4py import PETSc

    from solver.fem.elasticity import STALL_ITERATIONS

    s = HyperelasticSolver(rectangle_domain(nx=2, ny=2), NeoHookean(nu=0.3), "p1",
                           [Dirichlet("left", 0), Dirichlet("bottom", 1)], max_iterations=50)
    R = PETSc.SNES.ConvergedReason
    assert s._converged(s.snes, 0, (1.0, 0.0, 1.0)) == R.ITERATING
    for it in range(1, STALL_ITERATIONS):                  # |F| above its best: still trying
        assert s._converged(s.snes, it, (1.0, 1e-2, 2.0)) == R.ITERATING
    assert s._converged(s.snes, STALL_ITERATIONS, (1.0, 1e-2, 2.0)) == R.DIVERGED_DTOL
    assert s._converged(s.snes, 0, (1.0, 0.0, 1.0)) == R.ITERATING
    for it in range(1, 3 * STALL_ITERATIONS):              # slowly falling |F|: never gives up
        assert s._converged(s.snes, it, (1.0, 1e-2, 1.0 - 0.01 * it)) == R.ITERATING
    s.destroy()


@pytest.mark.parametrize("formulation, backtracked", [("mixed", 1), ("p2", 0)])
def test_secant_line_search_retries_from_half_steps_then_backtracks(formulation, backtracked):
    """Compressing a nearly incompressible block to half its height in one step: the secant
    (l2) line search meets an inverted trial state (|F| = inf) and cannot step back; the solve
    is retried from its start with the secant search from half steps, and where that meets an
    inverted state too (mixed, as measured), with backtracking. Either lands on the exact
    plane-strain stress (1e-8). Solved again from the same start at the same load, a half-step
    retry that met an inverted state is not tried again; after a solve at another load, it is."""
    mat = NeoHookean(mu=1.0, nu=0.4995)
    s = HyperelasticSolver(rectangle_domain(L=2.0, H=1.0), mat, formulation,
                           [Dirichlet("left", 0), Dirichlet("bottom", 1), Dirichlet("top", 1, per_load=1.0)],
                           linesearch="l2")
    start = s.save()
    s.solve(-0.5)
    assert (s.stats["half_step_retries"], s.stats["backtrack_retries"]) == (1, backtracked)
    assert s.reaction("top", 1) == pytest.approx(2.0 * uniaxial_plane_strain_stress(mat, 0.5), rel=1e-8)
    s.rollback(start)
    s.solve(-0.5)
    assert (s.stats["half_step_retries"], s.stats["backtrack_retries"]) == (2 - backtracked, 2 * backtracked)
    assert s.reaction("top", 1) == pytest.approx(2.0 * uniaxial_plane_strain_stress(mat, 0.5), rel=1e-8)
    from petsc4py import PETSc
    # the defaults are not left in PETSc's global options (they would become the next
    # solver's "given" options)
    assert not PETSc.Options().hasName("hyper_snes_linesearch_type")
    assert not PETSc.Options().hasName("hyper_snes_linesearch_damping")
    s.solve(0.1)                  # a plain step needs no retry
    assert (s.stats["half_step_retries"], s.stats["backtrack_retries"]) == (2 - backtracked, 2 * backtracked)
    # (converged to atol·|F| of the first, large step: 1e-6)
    assert s.reaction("top", 1) == pytest.approx(2.0 * uniaxial_plane_strain_stress(mat, 1.1), rel=1e-6)
    s.rollback(start)             # at another load than the last, the half steps are tried again
    s.solve(-0.5)
    assert (s.stats["half_step_retries"], s.stats["backtrack_retries"]) == (3 - backtracked, 3 * backtracked)
    s.destroy()


def test_both_predictors_reach_the_exact_stress():
    """A uniaxial plane-strain ramp to λ = 1.3: starting Newton from the secant extrapolation
    or from the last converged state changes the iterations, not the state (exact stress to
    1e-8 at every load); the secant start saves iterations on this smooth path. An unknown
    predictor is refused by name."""
    mat = NeoHookean(mu=1.0, nu=0.45)
    loads = [0.05 * k for k in range(1, 7)]
    iterations = {}
    for predictor in ("secant", "none"):
        s = HyperelasticSolver(rectangle_domain(L=2.0, H=1.0, nx=4, ny=2), mat, "mixed",
                               [Dirichlet("left", 0), Dirichlet("bottom", 1),
                                Dirichlet("top", 1, per_load=1.0)], predictor=predictor)
        iterations[predictor] = 0
        for t in loads:
            iterations[predictor] += s.solve(t)
            assert s.reaction("top", 1) == pytest.approx(
                2.0 * uniaxial_plane_strain_stress(mat, 1.0 + t), rel=1e-8)
        s.destroy()
    assert iterations["secant"] < iterations["none"], iterations
    with pytest.raises(InputError, match="predictor"):
        HyperelasticSolver(rectangle_domain(nx=2, ny=2), mat, "p1", predictor="tangent")


def test_a_reused_jacobian_reaches_the_exact_stress_with_fewer_factorizations():
    """The same uniaxial ramp with `reuse_jacobian`: the K factored last is kept while |F|
    falls tenfold per iteration (a modified Newton), so the solves of later loads reuse the
    K of earlier ones. The state is the same (exact stress to 1e-8 at every load) with fewer
    Jacobians assembled and factored."""
    mat = NeoHookean(mu=1.0, nu=0.45)
    loads = [0.02 * k for k in range(1, 11)]
    jacobians = {}
    for reuse in (False, True):
        s = HyperelasticSolver(rectangle_domain(L=2.0, H=1.0, nx=4, ny=2), mat, "mixed",
                               [Dirichlet("left", 0), Dirichlet("bottom", 1),
                                Dirichlet("top", 1, per_load=1.0)], predictor="none",
                               reuse_jacobian=reuse)
        for t in loads:
            s.solve(t)
            assert s.reaction("top", 1) == pytest.approx(
                2.0 * uniaxial_plane_strain_stress(mat, 1.0 + t), rel=1e-8)
        jacobians[reuse] = s.stats["jacobians"]
        s.destroy()
    assert jacobians[True] < jacobians[False], jacobians


def test_points_inverted_at_the_start_do_not_block_newton():
    """With an inversion mask (as the phase field sets it), a starting state that is already
    inverted at unmasked points (a broken point whose z rose again) is not rejected outright:
    those points are exempt for that solve, the others are still checked, and Newton
    converges to the exact homogeneous state; after the solve every unmasked point counts
    again."""
    import dolfinx.fem as fem

    from solver.fem import compat as C

    mat = NeoHookean(mu=1.0, nu=0.3)
    dom = rectangle_domain(L=1.0, H=1.0, nx=4, ny=4)
    mask = fem.Function(C.functionspace(dom.mesh, "DG", 0))
    mask.x.array[:] = 1.0
    s = HyperelasticSolver(dom, mat, "p1",
                           [Dirichlet("left", 0), Dirichlet("bottom", 1), Dirichlet("top", 1, per_load=1.0)],
                           inversion_mask=mask, ln_floor=1e-2)
    # an inverted start: u_x = −2x on the column x < 1/4 (det F = −1 there), a rigid shift
    # beyond (det F = 1)
    X = s.W.tabulate_dof_coordinates()
    s.w.x.array[::2] = np.where(X[:, 0] <= 0.25, -2.0 * X[:, 0], -0.5)
    s.w.x.scatter_forward()
    assert s.min_jacobian() == pytest.approx(-1.0)
    s.solve(0.1)
    assert s.stats["inverted_starts"] == 1
    assert s.min_jacobian() > 0                                # the converged state is admissible
    assert s.reaction("top", 1) == pytest.approx(uniaxial_plane_strain_stress(mat, 1.1), rel=1e-8)
    s.destroy()
