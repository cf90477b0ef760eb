"""Phase field with nucleation: a homogeneous bar nucleates where the strength surface says,
irreversibility holds, and bad input is named."""

import numpy as np
import pytest
from scipy.optimize import brentq

from helpers import rectangle_domain
from solver.fem.conditions import Dirichlet
from solver.errors import InputError, SolveError
from solver.physics.materials import NeoHookean
from solver.physics.nucleation import DruckerPragerNucleation, Strength, energy_principal, nominal_stresses
from solver.fem.phasefield import PhaseFieldSolver
from solver.physics.fracture import PhaseFieldModel

MAT = NeoHookean(mu=1.0, nu=0.45)
NUC = DruckerPragerNucleation(MAT, Strength.from_values(0.5, sigma_hs=1.5), Gc=0.05, eps=0.05, h=0.02)
MODEL = PhaseFieldModel(MAT, NUC)
BAR_BCS = [Dirichlet("left", 0), Dirichlet("bottom", 1), Dirichlet("top", 1, per_load=0.2)]


def plane_strain_onset():
    """λ at which the homogeneous plane-strain uniaxial state (s_xx = 0, λ_z = 1) reaches the
    strength surface: 2W − c_e − 3δG_c/(8ε) = 0 at z = 1."""
    def state(lam):
        return (brentq(lambda l1: nominal_stresses(MAT, (l1, lam, 1.0))[0], 0.2, 2.0), lam, 1.0)

    def drive(lam):
        st = state(lam)
        return NUC.driving(nominal_stresses(MAT, st), 1.0, float(energy_principal(MAT, st)))
    return brentq(drive, 1.0001, 3.0)


@pytest.fixture(scope="module")
def bar():
    pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=50, ny=10), MODEL, BAR_BCS)
    yield pf, plane_strain_onset()
    pf.destroy()


def test_homogeneous_bar_nucleates_at_the_strength_surface(bar):
    """z stays 1 up to 0.995 λ_c and has dropped by 1.01 λ_c (λ_c from the strength surface)."""
    pf, lam_c = bar
    pf.ramp([0.5 * (lam_c - 1), 0.995 * lam_c - 1.0])
    assert pf.min_z() == pytest.approx(1.0, abs=1e-8)
    pf.ramp([1.01 * lam_c - 1.0], max_step=0.002)
    assert pf.min_z() < 0.99


def test_irreversibility_on_unloading(bar):
    """Strict irreversibility: unloading after damage never lets z grow back."""
    pf, lam_c = bar
    pf.ramp([1.05 * lam_c - 1.0], max_step=0.005)
    z_loaded = pf.z.x.array.copy()
    assert z_loaded.min() < 0.9
    pf.ramp([0.5 * (lam_c - 1.0)], max_step=0.02)
    assert np.all(pf.z.x.array <= z_loaded + 1e-12)
    e = pf.energies()
    assert e["dissipated"] > 0 and e["elastic"] > 0


@pytest.mark.parametrize("model, kwargs, key", [({"eta": 0.0}, {}, "eta"),
                                                ({"volumetric": "shear"}, {}, "volumetric"),
                                                ({}, {"irreversibility": "soft"}, "irreversibility")])
def test_bad_phase_field_input(model, kwargs, key):
    with pytest.raises(InputError, match=key):
        PhaseFieldSolver(rectangle_domain(nx=2, ny=2), PhaseFieldModel(MAT, NUC, **model), BAR_BCS, **kwargs)


def notched_strip(tmp, acceleration, switch="implicit"):
    """Quarter of a 6 mm strip with a centre crack under a nominal traction (helpers'
    cracked_strip, ε = 0.1 mm, h = ε/5 ahead of the tip): a damage zone grows at the tip over
    two load steps (0.6 and 0.8 of the Griffith load)."""
    from helpers import cracked_strip

    pf, sig_c, _ = cracked_strip(tmp, 0.1, width=6.0, path=(1.0, 1.5), acceleration=acceleration,
                                 switch=switch)
    passes = []
    pf.ramp([0.6 * sig_c, 0.8 * sig_c], lambda t, st: passes.append(st.newton_iterations))
    out = sum(passes), pf.min_z(), pf.energies()["dissipated"]
    pf.destroy()
    return out


def test_anderson_acceleration_saves_passes_same_result(tmp_path):
    """Anderson-accelerated alternate minimisation: same state (to the staggered tolerance),
    at most 60 % of the plain passes."""
    plain = notched_strip(tmp_path, "none")
    fast = notched_strip(tmp_path, "anderson")
    assert fast[1] == pytest.approx(plain[1], abs=5e-4)
    assert fast[2] == pytest.approx(plain[2], rel=3e-3)
    assert plain[1] < 0.8            # the tip has damaged
    assert fast[0] <= 0.6 * plain[0]


def test_lagged_compression_switch_gives_the_same_state(tmp_path):
    """Holding the (1 − sgn I₁) switch fixed during the passes and updating it between rounds
    ends in the same state as the implicit switch (to the staggered tolerance)."""
    implicit = notched_strip(tmp_path, "anderson")
    lagged = notched_strip(tmp_path, "anderson", switch="lagged")
    assert lagged[1] == pytest.approx(implicit[1], abs=5e-4)
    assert lagged[2] == pytest.approx(implicit[2], rel=3e-3)


def test_failed_step_restores_u_z_and_predictor():
    """A step that fails (here: too few staggered passes) leaves u, its predictor history, z
    and the load exactly as they were, so that the cut-back retry starts from the last
    converged state: the retried step ends where a solver that never failed ends (1e-9)."""
    lam_c = plane_strain_onset()
    loads = [0.5 * (lam_c - 1.0), 0.9 * (lam_c - 1.0)]
    target = 1.04 * lam_c - 1.0
    ref = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=25, ny=5), MODEL, BAR_BCS)
    ref.ramp(loads)
    ref.solve(target)
    pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=25, ny=5), MODEL, BAR_BCS, max_passes=1)
    pf.ramp(loads)
    before = (pf.elastic.x.array.copy(), [h[1].copy() for h in pf.elastic._history], pf.z.x.array.copy())
    with pytest.raises(SolveError, match="staggered iterations did not converge"):
        pf.solve(target)
    assert pf.current_load == pf.elastic.current_load == loads[-1]
    assert np.array_equal(pf.elastic.x.array, before[0]) and np.array_equal(pf.z.x.array, before[2])
    assert all(np.array_equal(a, b[1]) for a, b in zip(before[1], pf.elastic._history))
    pf.max_passes = 200
    pf.solve(target)
    assert ref.min_z() < 0.99
    assert np.abs(pf.z.x.array - ref.z.x.array).max() < 1e-9
    ref.destroy()
    pf.destroy()


@pytest.mark.parametrize("hold", [True, False])
def test_broken_points_stay_broken_within_a_step(hold):
    """A z map that heals and breaks points in turn (z = 0.01, 0.03, 0.01, ...; the cycle seen
    at an old crack tip). With hold_broken, a point that was broken at the start of the step
    (z = 0.04) is held at the lowest z that u converged with, and the second pass changes
    nothing. A point intact at the start of the step is not held, so the same cycle there, or
    anywhere without the hold, runs to max_passes."""
    for start, cycles in ((0.04, not hold), (1.0, True)):
        pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=10, ny=2), MODEL, BAR_BCS,
                              acceleration="none", max_passes=12, hold_broken=hold)
        n, calls = pf.n_owned, []
        z0 = np.ones(len(pf.z.x.array))
        z0[0] = start
        pf.set_z(z0)

        def cycling_z():
            calls.append(1)
            z = np.ones(n)
            z[0] = 0.01 if len(calls) % 2 else 0.03
            pf.z.x.array[:n] = np.minimum(z, pf.ub.array)   # what the bound-constrained solve returns
            pf.z.x.scatter_forward()
            return 1

        pf._solve_z = cycling_z
        if cycles:
            with pytest.raises(SolveError, match="did not converge in 12 passes"):
                pf.solve(0.001)
            assert len(calls) == 12
        else:
            assert pf.solve(0.001) == 2
            assert pf.z.x.array[0] == pytest.approx(0.01) and pf.ub.array[0] == pytest.approx(0.01)
        pf.destroy()


@pytest.mark.parametrize("origin, expected", [((0.0, 0.0), (0.7, 0.15)), (None, (0.2, 0.1))])
def test_broken_extents_from_the_crossing_point_or_of_a_nucleated_zone(origin, expected):
    """A broken patch 0.5 ≤ x ≤ 0.7, 0.05 ≤ y ≤ 0.15 (mm) of a 1 × 0.2 mm bar: with a crossing
    point the extents are its reach from there (0.7, 0.15); without one (no pre-crack) they are
    the patch's own size (0.2, 0.1), so that a crack nucleated away from the centre is not
    counted as grown from it. Exact on the nodes of the 0.02 × 0.05 mm grid."""
    pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=50, ny=4), MODEL, BAR_BCS, origin=origin)
    X = pf.coords
    inside = (X[:, 0] > 0.5 - 1e-9) & (X[:, 0] < 0.7 + 1e-9) & (X[:, 1] > 0.05 - 1e-9) & (X[:, 1] < 0.15 + 1e-9)
    assert pf.broken_extent() == (0.0, 0.0)
    pf.set_z(np.where(inside, 0.0, 1.0))
    assert pf.broken_extent() == pytest.approx(expected, abs=1e-9)
    pf.destroy()


def test_broken_cell_size_is_the_longest_edge_in_the_broken_zone():
    """The size that says whether a broken zone still resolves ε: the longest edge (mm) of the
    cells with a broken vertex, and where that cell is. On the 0.02 × 0.05 mm grid of a bar
    every cell's longest edge is its diagonal, √(0.02² + 0.05²) mm; nothing broken gives 0."""
    pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=50, ny=4), MODEL, BAR_BCS, origin=None)
    assert pf.broken_cell_size()[0] == 0.0
    X = pf.coords
    node = np.argmin(np.hypot(X[:, 0] - 0.6, X[:, 1] - 0.1))
    z = np.ones(len(X))
    z[node] = 0.0
    pf.set_z(z)
    h, x, y = pf.broken_cell_size()
    assert h == pytest.approx(np.hypot(0.02, 0.05), rel=1e-9)
    assert np.hypot(x - 0.6, y - 0.1) < 0.05      # a cell touching the broken node
    pf.destroy()


def test_a_broken_zone_away_from_the_pre_crack_is_not_its_growth():
    """A pre-crack along y = 0.1 from x = 0 to 0.2 mm of the 1 × 0.2 mm bar: a broken band from
    its tip to x = 0.4 is its growth (extent 0.4 from the origin), while a broken patch
    0.6 ≤ x ≤ 0.8 that does not touch it is a crack nucleated elsewhere: not counted in the
    extents, and reported with its centre (0.7, 0.1) and size 0.2 × 0.1 mm. Exact on the
    nodes of the 0.02 × 0.05 mm grid (broken points within 0.5 h of the pre-crack count as
    touching it)."""
    pf = PhaseFieldSolver(rectangle_domain(L=1.0, H=0.2, nx=50, ny=4), MODEL, BAR_BCS, origin=(0.0, 0.1))
    pf.precrack = ([(0.0, 0.1, 0.2, 0.1)], 0.01)
    X = pf.coords
    on_line = np.abs(X[:, 1] - 0.1) < 1e-9
    band = on_line & (X[:, 0] > 0.2 - 1e-9) & (X[:, 0] < 0.4 + 1e-9)
    patch = (X[:, 0] > 0.6 - 1e-9) & (X[:, 0] < 0.8 + 1e-9) & (X[:, 1] > 0.05 - 1e-9) & (X[:, 1] < 0.15 + 1e-9)
    for broken, extent, away_x in ((patch, (0.0, 0.0), 0.7), (band | patch, (0.4, 0.0), 0.7),
                                   (band, (0.4, 0.0), None)):
        pf.z.x.array[:] = np.where(broken, 0.0, 1.0)
        assert pf.broken_extent() == pytest.approx(extent, abs=1e-9)
        away = pf.broken_elsewhere()
        if away_x is None:
            assert away is None
        else:
            assert (away["x"], away["y"], away["size_x"], away["size_y"]) == pytest.approx(
                (away_x, 0.1, 0.2, 0.1), abs=1e-9)
    pf.destroy()
