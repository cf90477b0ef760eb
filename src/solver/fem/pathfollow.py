"""Damage-controlled path following of the staggered phase-field solver.

Under load control a crack that runs at fixed stretch is followed by the staggered passes about
one element per pass, with no converged state in between, and a snap-back (the equilibrium
path turning back in λ) cannot be followed at all. Here the load t = λ − 1 is an unknown of the
step, and the step prescribes the damage instead:

    ∫ (z_n − z) dΩ = Δd       (the model's measure: mm² per unit depth, mm³ per radian)

Each pass solves u at the current t (the Newton of the load-controlled passes), then picks the
t at which the z solve meets Δd, with u scaled by t/t_k. The scaling is exact on the plates,
whose displacement is linear in t, and it changes nothing at the fixed point (t_k = t). At
fixed u-shape the damage of the z solve grows with t (the z problem is convex, its driving
force grows with the strain), so this is a scalar root, found by secant within a bracket. At
the fixed point u is in equilibrium at t, z is the z solve's minimiser within the bounds, and
the step has added Δd of damage. Anderson acceleration runs on (z, t) together.

The first pass of a step is an ordinary one at the predicted t: before u has seen the new
damage, its field is not yet localised there, and the constraint would ask for a much larger t.
The prediction extrapolates (t, u, z) from the last two path states (the secant predictor of
path following). A step that fails is tried again with half the increment; after a step that
needed no halving the next one doubles it, back up to the given increment, and beyond it, up
to MAX_GROWTH times, after an easy step, but not past CEILING times an increment that failed
lately (the ceiling rises by RELAX per step that needs no halving): without it every doubling
failed in turn and cost a failed attempt each.

What the next step depends on (the predictor's last state, the increments, the root's slope)
is `state()`, which a run checkpoints so that a resumed run takes the same path steps.
"""

import logging

import numpy as np
from mpi4py import MPI

import dolfinx.fem as fem

from ..errors import Limit, SolveError
from .anderson import Anderson

log = logging.getLogger(__name__)

#: a step has converged when, besides max|Δz| < tol_z, t changed by less than this in its last
#: pass (a change of 1e-6 in λ moves the force by about 1e-5 of itself here)
LOAD_TOL = 1e-6
#: Anderson's weight of t against the z entries (t moves by ~1e-3 per pass where z moves by ~1e-2)
LOAD_WEIGHT = 10.0
#: the root in t is accepted within this fraction of Δd
DAMAGE_RTOL = 1e-3
MAX_ROOT_EVALUATIONS = 12
#: after a step of at most EASY passes without a halving the next increment may double up to
#: MAX_GROWTH times the given one (damage that spreads over coarse cells, or grows at a
#: nearly fixed λ, would need many steps of the given increment)
EASY, MAX_GROWTH = 10, 8.0
#: after a halving the increment stays below CEILING × the one that failed; the ceiling rises
#: by RELAX per step without a halving
CEILING, RELAX = 0.75, 1.25


class DamageControl:
    """Path steps of `solver` (a PhaseFieldSolver that has converged a load step), each adding
    `increment` of damage ∫(z_n − z) dΩ (the model's measure; after easy steps up to
    MAX_GROWTH times that, after a failed one half of it). `trust`: the largest change
    of t in one pass (a z update far beyond what u has followed makes the u Newton fail);
    `max_halvings`: how often a failed step is tried again with half the increment."""

    def __init__(self, solver, increment, trust=1e-2, max_halvings=5):
        if not increment > 0:
            raise ValueError("the damage increment must be positive")
        self.pf, self.increment, self.trust, self.max_halvings = solver, float(increment), trust, max_halvings
        self._z_n = fem.Function(solver.Vz)
        self._damage = fem.form((self._z_n - solver.z) * solver.elastic.dx)
        self._history = []       # the last two path states (t, w, z), for the predictor
        self._last = self.increment   # the increment the last step took
        self._next = self.increment   # the increment the next step tries first
        self._slope = None        # d(damage)/dt of the last root, mm² per unit load
        self._ceiling = np.inf    # the increment stays below this (lowered by a failure)
        self.stats = {"steps": 0, "halvings": 0, "root_z_solves": 0}

    # ------------------------------------------------------------------ the damage and its root
    def damage(self):
        """∫ (z_n − z) dΩ since the start of the step (collective)."""
        return self.pf.comm.allreduce(fem.assemble_scalar(self._damage), op=MPI.SUM)

    def _set_w(self, w):
        el = self.pf.elastic
        el.w.x.array[: len(w)] = w
        el.w.x.scatter_forward()

    def _damage_at(self, t, t_k, w_k, z_start):
        """The damage after a z solve from z_start with u = w_k · t/t_k."""
        pf = self.pf
        self._set_w(w_k * (t / t_k))
        pf.z.x.array[:] = z_start
        pf.z.x.scatter_forward()
        pf._solve_z()
        self.stats["root_z_solves"] += 1
        return self.damage()

    def _root(self, t_k, w_k, z_start, target):
        """The t within trust of t_k whose z solve adds `target` of damage (leaves z there)."""
        f = lambda t: self._damage_at(t, t_k, w_k, z_start) - target
        tol = DAMAGE_RTOL * target
        t0, f0 = t_k, f(t_k)
        below, above = (t0, f0) if f0 < 0 else None, (t0, f0) if f0 > 0 else None
        slope = self._slope if self._slope else max(abs(target / max(t_k, 1e-3)), 1e-12)
        t1 = t0 - f0 / slope
        for _ in range(MAX_ROOT_EVALUATIONS):
            if abs(f0) <= tol:
                break
            t1 = float(np.clip(t1, t_k - self.trust, t_k + self.trust))
            f1 = f(t1)
            if f1 < 0 and (below is None or t1 > below[0]):
                below = (t1, f1)
            if f1 > 0 and (above is None or t1 < above[0]):
                above = (t1, f1)
            if t1 != t0 and f1 != f0:
                s = (f1 - f0) / (t1 - t0)
                if s > 0:
                    self._slope = s
            t0, f0 = t1, f1
            if abs(f0) <= tol:
                break
            nxt = t0 - f0 / self._slope if self._slope else None
            if below and above and (nxt is None or not below[0] < nxt < above[0]):
                nxt = below[0] - below[1] * (above[0] - below[0]) / (above[1] - below[1])   # regula falsi
            if nxt is None or (f0 < 0 and t0 >= t_k + self.trust) or (f0 > 0 and t0 <= t_k - self.trust):
                break    # at the edge of the trust region: that pass takes the edge
            t1 = nxt
        return t0

    # ------------------------------------------------------------------ one step
    def step(self, guess=None):
        """One path step from the converged state; returns the passes of the attempt that
        converged. `guess`: the first pass's t when there is no path history yet (default:
        the current load). Raises SolveError (state restored) after `max_halvings`."""
        pf = self.pf
        el = pf.elastic
        start = (el.save(), pf.z.x.array.copy())       # (x, history, load), z: converged, z_u = z
        self._history = (self._history + [(pf.current_load, start[0][0], start[1])])[-2:]
        target, halvings = self._next, 0
        while True:
            t = self._predict(min(1.0, target / self._last), guess)
            try:
                k, t = self._passes(t, target)
                break
            except Limit:
                pf._restore(*start)
                raise
            except SolveError as err:
                extent = pf.broken_extent()      # of the failed attempt's last iterate
                pf._restore(*start)
                if halvings == self.max_halvings:
                    pf.failed_extent = extent    # what the failed run says it saw
                    raise SolveError(f"{err.reason}; gave up after {halvings} halvings of the damage "
                                     f"increment (to {target:.3g})", pf.current_load) from None
                log.debug("path step with increment %.3g failed (%s); halved", target, err.reason)
                target *= 0.5
                halvings += 1
                self.stats["halvings"] += 1
        el.solve(t)     # u at the final z (one or two Newton iterations), accepted at t
        pf.z_u.x.array[:] = pf.z.x.array
        pf.z_step = pf.z.x.array.copy()
        pf.current_load, pf.last_iterations = t, k
        pf.stats["passes"] += k
        self._last = target
        if not halvings:    # back towards the given increment, beyond it after an easy step
            self._next = min(2.0 * target, (MAX_GROWTH if k <= EASY else 1.0) * self.increment, self._ceiling)
            self._ceiling *= RELAX
        else:
            self._next, self._ceiling = target, CEILING * 2.0 * target
        self.stats["steps"] += 1
        return k

    def state(self):
        """(meta, arrays): what the next step depends on besides the converged state, JSON-able
        and this rank's arrays ("path_w" over the w dofs, "path_z" over the z dofs: the last
        step's start, the predictor's other point; empty before the first step)."""
        meta = {"last": self._last, "next": self._next, "slope": self._slope,
                "ceiling": None if np.isinf(self._ceiling) else self._ceiling}
        if not self._history:
            return meta, {}
        t, w, z = self._history[-1]
        return {**meta, "t": t}, {"path_w": w, "path_z": z}

    def take_up(self, meta, arrays):
        """Go on from a `state()` saved after a step (arrays: this rank's, localized)."""
        self._last, self._next, self._slope = meta["last"], meta["next"], meta["slope"]
        self._ceiling = np.inf if meta["ceiling"] is None else meta["ceiling"]
        if "t" in meta:
            self._history = [(meta["t"], arrays["path_w"].copy(), arrays["path_z"].copy())]

    def _predict(self, r, guess):
        """Set (u, z) to the secant extrapolation of the last two path states by r (shortened
        while it would invert the intact material); returns the predicted t."""
        pf = self.pf
        t_b, w_b, z_b = self._history[-1]
        if len(self._history) < 2:
            return t_b if guess is None else guess
        t_a, w_a, z_a = self._history[0]
        for _ in range(4):
            self._set_w(w_b + r * (w_b - w_a))
            if pf.elastic.min_jacobian() > 0:
                break
            r *= 0.5
        else:
            r = 0.0
            self._set_w(w_b)
        pf.z.x.array[:] = np.clip(z_b + r * (z_b - z_a), 0.0, z_b)    # within the step's bounds
        pf.z.x.scatter_forward()
        return t_b + r * (t_b - t_a)

    def _passes(self, t, target):
        """Staggered passes with t as an unknown until max|Δz| < tol_z and t has settled;
        returns (passes, t). Raises SolveError."""
        pf = self.pf
        comm, n = pf.comm, pf.n_owned
        pf._upper_bound()
        self._z_n.x.array[:] = pf.z_step
        if pf.switch_mode == "lagged":
            pf._update_switch()
        accel = Anderson(pf.anderson_depth, comm) if pf.acceleration == "anderson" else None
        pf._damping = 1.0
        weight = LOAD_WEIGHT if comm.rank == 0 else None   # t is one entry, held by rank 0
        for k in range(1, pf.max_passes + 1):
            if not t > 0:
                raise SolveError(f"the path reached λ = {1.0 + t:.5g}: the layer no longer carries "
                                 "tension there", pf.current_load)
            pf._check_budget(k, t)
            pf.passes_used += 1
            pf.stats["u_newton"] += pf._solve_u(t, accel)
            pf._hold_broken()
            z_old = pf.z.x.array.copy()
            w_k = pf.elastic.w.x.array[: len(pf.elastic.x.array)].copy()
            if k == 1:
                pf._solve_z()
                t_new = t
            else:
                t_new = self._root(t, w_k, z_old, target)
            change = comm.allreduce(float(np.abs(pf.z.x.array[:n] - z_old[:n]).max(initial=0.0)), op=MPI.MAX)
            if log.isEnabledFor(logging.DEBUG):
                log.debug("path pass %d: λ−1 %.7g → %.7g, max|Δz| = %.3g, damage %.4g of %.4g", k, t,
                          t_new, change, self.damage(), target)
            # (no `on_pass`: its rules end a load step whose crack runs at fixed λ; a path step
            # adds a bounded damage, and is tabled and checked once it has converged)
            if k > 1 and change < pf.tol_z and abs(t_new - t) < LOAD_TOL:
                self._set_w(w_k * (t_new / t))
                return k, t_new
            t_next = t_new
            if accel is not None:
                old = np.append(z_old[:n], [weight * t] if weight else [])
                new = np.append(pf.z.x.array[:n], [weight * t_new] if weight else [])
                x = accel.update(old, new)
                pf.z.x.array[:n] = np.clip(x[:n], 0.0, pf.ub.array)
                pf.z.x.scatter_forward()
                t_next = comm.bcast(float(x[n] / weight) if weight else None, root=0)
                t_next = float(np.clip(t_next, t - self.trust, t + self.trust))
            self._set_w(w_k * (t_next / t))      # the next u solve starts from u scaled to its t
            t = t_next
        raise SolveError(f"damage-controlled passes did not converge in {pf.max_passes} passes "
                         f"(last max|Δz| = {change:.2g})", pf.current_load)
