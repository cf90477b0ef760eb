"""The z updates that u cannot follow (`PhaseFieldSolver._solve_u`), with an elastic stepper
that fails whenever z has moved more than a set amount since the z of its last converged u:
a too large update is halved until u follows, the next update of the step starts from the
damping that worked, and the damping doubles back to 1 once u follows at once."""

from types import SimpleNamespace

import numpy as np
import pytest
from mpi4py import MPI

from solver.errors import SolveError
from solver.fem.phasefield import PhaseFieldSolver
from solver.fem.staggered import StaggeredOptions


class Elastic:
    """Fails a solve when max|z − z_u| > `reach`; counts the attempts."""

    def __init__(self, pf, reach):
        self.pf, self.reach, self.attempts = pf, reach, 0

    def solve(self, t, rtol=None, max_it=None):
        self.attempts += 1
        if np.abs(self.pf.z.x.array - self.pf.z_u.x.array).max() > self.reach * (1 + 1e-12):
            raise SolveError("inverted", 0.0)
        return 2


def function(values):
    return SimpleNamespace(x=SimpleNamespace(array=np.array(values, dtype=float), scatter_forward=lambda: None))


def solver(reach):
    pf = PhaseFieldSolver.__new__(PhaseFieldSolver)
    pf.z, pf.z_u = function([1.0, 1.0]), function([1.0, 1.0])
    pf.comm, pf.n_owned, pf.max_z_halvings = MPI.COMM_SELF, 2, 6
    pf.options = StaggeredOptions()
    pf.stats, pf.timings, pf._damping = {"z_halvings": 0}, {"u": 0.0}, 1.0
    pf.elastic = Elastic(pf, reach)
    return pf


def update(pf, step):
    """A z update of `step` at the first point (as a pass's z solve would give), then u."""
    pf.z.x.array[0] = pf.z_u.x.array[0] - step
    return pf._solve_u(0.01)


def test_an_update_u_cannot_follow_is_halved_and_the_next_starts_damped():
    """u follows updates of at most 0.1. An update of 0.4 is halved twice (3 attempts); the
    next update of 0.4 starts at the damping 1/4 that worked and is followed at once
    (1 attempt, where the full update would take 3 again); after it the damping is 1/2, so the
    third update of 0.2 is followed at once too, and the damping is back to 1."""
    pf = solver(0.1)
    update(pf, 0.4)
    assert pf.elastic.attempts == 3 and pf.stats["z_halvings"] == 2
    assert pf.z_u.x.array[0] == pytest.approx(0.9)          # 1 − 0.4/4
    assert pf._damping == pytest.approx(0.25)
    update(pf, 0.4)
    assert pf.elastic.attempts == 4 and pf.stats["z_halvings"] == 2
    assert pf.z_u.x.array[0] == pytest.approx(0.8)
    assert pf._damping == pytest.approx(0.5)
    update(pf, 0.2)
    assert pf.elastic.attempts == 5 and pf.z_u.x.array[0] == pytest.approx(0.7)
    assert pf._damping == pytest.approx(1.0)


def test_updates_that_u_follows_are_taken_whole():
    """Without a failure nothing is damped: each update is taken as the z solve gave it."""
    pf = solver(0.1)
    for _ in range(3):
        update(pf, 0.1)
    assert pf.elastic.attempts == 3 and pf.stats["z_halvings"] == 0
    assert pf.z_u.x.array[0] == pytest.approx(0.7)


def test_an_update_that_no_halving_makes_followable_fails_the_solve():
    """u never follows (reach 0): the halvings run out and the SolveError reaches the caller."""
    pf = solver(0.0)
    with pytest.raises(SolveError):
        update(pf, 0.4)
    assert pf.stats["z_halvings"] == 6
