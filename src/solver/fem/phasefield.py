"""The staggered phase-field solver at finite strain: it receives a `PhaseFieldModel`
(solver.physics.fracture: the energy, the degradation and the z-equation) and solves it.

Each load step is solved by staggered alternate minimisation: u by Newton at fixed z (the
elasticity solver with degraded W; the l2 line search, because after a z update that opens the
crack further the backtracking one takes many short steps: the Fig. 3(a) ν = 0.4995 run grew
its arm by a in 159 s instead of 249 s), z by PETSc's bound-constrained Newton (`vinewtonrsls`) at
fixed u, until z stops changing. Irreversibility is strict (z ≤ z of the last step) by default;
"threshold" freezes only where z ≤ 0.05, as the group's own codes do. Within a step, a point
that was broken (z < 0.05) at its start keeps the lowest z of the passes so far (`hold_broken`):
near an old crack tip such a point otherwise healed and broke in turn and the passes cycled.

Plane strain, or axisymmetric with ``axisymmetric=True`` (passed on to the elasticity solver):
then the principal stretches are the in-plane ones and the hoop stretch λ_θ = 1 + u_r/r, and
every integral is weighted by r through the elasticity solver's measure (per radian).
"""

import logging
import time

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc

import dolfinx.fem as fem
import dolfinx.fem.petsc as fpetsc

from ..errors import Limit, PassLimit, SolveError, TimeLimit, Unstable
from ..physics.fracture import BROKEN
from ..physics.materials import bulk_degradation
from ..physics.nucleation import nominal_stresses
from . import assembly, dofkeys, loading, transfer
from . import compat as C
from .anderson import Anderson
from .elasticity import HyperelasticSolver
from .staggered import StaggeredOptions
from .meshmetrics import connected_to, distance_to_segments, longest_edges

log = logging.getLogger(__name__)

#: with `u_rtol_passes`, the u of the pass after one that changed z by this many tol_z or more
#: is solved loosely: an error of that relative size in u moves the next z by about that
#: fraction of a change that is far from the tolerance anyway
LOOSE_ABOVE = 10.0


class PhaseFieldSolver:
    """Staggered u–z solver of `model` (a PhaseFieldModel) on `domain`; `solve(t)` is one load
    step (a `loading` stepper). Keyword options that name a `StaggeredOptions` field set it; the
    others go to `HyperelasticSolver` (e.g. tractions, axisymmetric, linesearch).
    `z_intact`: boundary groups where z = 1 (the plates); `origin`: the crossing point of the
    pre-crack's arms for the broken extents (None without pre-crack: the extents are then the
    size of the broken zone, wherever it nucleated); `ln_floor`: see `log_extended`."""

    def __init__(self, domain, model, dirichlet=(), z_intact=(), formulation="mixed",
                 origin=(0.0, 0.0), ln_floor=1e-2, **options):
        opts, elastic_options = StaggeredOptions.split(options)
        self.options = opts
        material, nuc = model.material, model.nucleation
        tension_only = model.tension_only
        self.domain, self.model, self.material, self.nuc = domain, model, material, nuc
        self.irreversibility, self.tol_z, self.max_passes = opts.irreversibility, opts.tol_z, opts.max_passes
        self.deadline = None     # time.perf_counter() past which a solve raises TimeLimit
        self.max_total_passes = None   # staggered passes (all steps, all attempts) before PassLimit
        self.passes_used = 0
        # called after every staggered pass with (load t of the step, largest broken extents of
        # the step so far in mm, pass number, broken_parts of the pass): a run may end a step
        # whose crack runs at fixed load (by raising)
        self.on_pass = None
        self.max_growth = opts.max_growth
        self.max_z_halvings = int(opts.max_z_halvings)
        self.hold_broken = bool(opts.hold_broken)
        self.origin = None if origin is None else tuple(origin)
        # (segments [(x0, y0, x1, y1)], touch mm) of a pre-crack: the broken zone's extents are
        # of its part attached to them (broken_parts); None: of every broken point
        self.precrack = None
        self.failed_extent = None         # largest broken extents seen in failed steps since the last success
        self.acceleration, self.anderson_depth = opts.acceleration, int(opts.anderson_depth)
        self.switch_mode, self.max_switch_rounds = opts.switch, int(opts.max_switch_rounds)
        msh = domain.mesh
        self.comm = msh.comm
        self.Vz = C.functionspace(msh, "Lagrange", 1)
        self.z = fem.Function(self.Vz, name="z")
        self.z.x.array[:] = 1.0
        self.z_step = self.z.x.array.copy()      # z at the start of the step (restore point)
        z = self.z
        # the mixed pressure is the degraded one (materials.energy); the z-equation needs the
        # undegraded κ(J − 1) of the current u, i.e. at the z of the last u solve (z_u), held
        # fixed in the z solve as J − 1 would be
        self.z_u = fem.Function(self.Vz)
        self.z_u.x.array[:] = 1.0
        # det F ≤ 0 is rejected where the material is intact now and was so when u last
        # converged: a point broken then may have distorted past J = 0, and a z pass that heals
        # it (within the step's bounds) must not make Newton's starting state inadmissible
        self.elastic = HyperelasticSolver(domain, material, formulation, dirichlet,
                                          degradation=model.degradations(z),
                                          tension_only=tension_only, ln_floor=ln_floor,
                                          inversion_mask=ufl.min_value(z, self.z_u) - BROKEN,
                                          petsc_prefix="pf_u_",
                                          **{"linesearch": "l2", "predictor": "none", "reuse_jacobian": True,
                                             **elastic_options})
        el = self.elastic
        dx = el.dx

        # z-problem: residual of the z-equation tested with y, its Jacobian by UFL
        F = el.F
        p = None
        if formulation == "mixed":
            p = el.p / bulk_degradation(model.degradations(self.z_u)[1], el.p, tension_only)
        W = material.degradable_energy(F, p, tension_only=tension_only, ln_floor=ln_floor,
                                       hoop=el.hoop)
        # principal stretches: the in-plane ones and the out-of-plane 1 or λ_θ (a principal
        # direction in plane strain and in torsion-free axisymmetry alike)
        l1, l2 = material.principal_stretches(F)
        s = nominal_stresses(material, (l1, l2, 1.0 if el.hoop is None else el.hoop), p, ln_floor)
        y, dz = ufl.TestFunction(self.Vz), ufl.TrialFunction(self.Vz)
        # The compression switch (1 − sgn I₁) of c_e is discontinuous in u; near a crack tip,
        # where W is large, flipping it inside the staggered passes can trap them in a cycle.
        # "lagged" holds it cell-wise fixed during the passes and updates it between rounds.
        switch_field = None
        if self.switch_mode == "lagged":
            V0 = C.functionspace(msh, "DG", 0)
            self.switch = fem.Function(V0)
            self._switch_expr = fem.Expression(nuc.compression_switch(s), V0.element.interpolation_points())
            switch_field = self.switch
        R = model.z_residual(z, y, s, W, switch_field) * dx
        self.R = R
        self.R_form = fem.form(R)
        self.J_form = fem.form(ufl.derivative(R, z, dz))
        self.bcs_z = [fem.dirichletbc(PETSc.ScalarType(1.0),
                                      fem.locate_dofs_topological(self.Vz, 1, domain.facets(name)),
                                      self.Vz) for name in z_intact]
        self.energy_forms = {"elastic": fem.form(el.W_density * dx),
                             "dissipated": fem.form(model.dissipation(z) * dx)}
        self.A = fpetsc.create_matrix(self.J_form)
        self.b = fpetsc.create_vector(self.R_form)
        self.zx = C.petsc_vec(self.z)
        self.z_iter = self.zx.copy()              # SNES iterate (see the elasticity solver)
        self.lb, self.ub = self.zx.duplicate(), self.zx.duplicate()
        self.lb.set(0.0)
        self.snes = assembly.make_snes(
            self.comm, "pf_z_", {"snes_type": "vinewtonrsls", "ksp_type": "preonly", "pc_type": "lu",
                                 "pc_factor_mat_solver_type": "mumps"},
            self._residual, self.b, self._jacobian, self.A)
        self.snes.setTolerances(rtol=1e-9, atol=1e-10, max_it=50)
        self.coords = self.Vz.tabulate_dof_coordinates()[:, :2]
        self._keys = None
        self.n_owned = self.Vz.dofmap.index_map.size_local
        # the owned cells' z dofs (P1: their vertices) and longest edges, mm: is a broken
        # zone on a mesh that resolves ε?
        self._cell_dofs = C.cell_dofs(self.Vz)[: msh.topology.index_map(msh.topology.dim).size_local]
        self._cell_h = longest_edges(self.coords, self._cell_dofs)
        # the longest edge of the (local) cells around each dof, mm
        every = C.cell_dofs(self.Vz)
        self._node_h = np.zeros(len(self.coords))
        np.maximum.at(self._node_h, every, longest_edges(self.coords, every)[:, None])
        self.monolithic_after = opts.monolithic_after
        self.monolithic = None
        if self.monolithic_after is not None:
            from .monolithic import MonolithicNewton
            self.monolithic = MonolithicNewton(self)
        self.current_load = 0.0
        self.last_iterations = 0
        self.stats = {"passes": 0, "u_newton": 0, "z_newton": 0, "z_halvings": 0}
        self.timings = {"u": 0.0, "z": 0.0}

    # ---------------------------------------------------------------- z callbacks
    def _residual(self, snes, x, b):
        assembly.set_state(x, self.zx)
        assembly.residual(b, self.R_form, self.J_form, self.bcs_z, self.zx)

    def _jacobian(self, snes, x, A, P):
        assembly.set_state(x, self.zx)
        assembly.jacobian(A, self.J_form, self.bcs_z)

    def _upper_bound(self):
        """z ≤ z of the last step (strict), or only where that is broken (threshold)."""
        zs = self.z_step[: len(self.ub.array)]
        self.ub.array[:] = zs if self.irreversibility == "strict" else np.where(zs <= BROKEN, zs, 1.0)
        self._held = (zs < BROKEN) if self.hold_broken else None

    def _hold_broken(self):
        """Tighten the bound of the points broken at the start of the step to the z that u has
        just converged with: near an old tip such a point healed and broke in turn, and the
        passes cycled. Points intact at the step start stay free (Anderson's extrapolation can
        break them transiently)."""
        if self._held is not None:
            ub = self.ub.array
            ub[self._held] = np.minimum(ub[self._held], self.z_u.x.array[: len(ub)][self._held])

    def _solve_z(self):
        t0 = time.perf_counter()
        self.zx.copy(self.z_iter)
        self.snes.setVariableBounds(self.lb, self.ub)
        with np.errstate(all="ignore"):
            self.snes.solve(None, self.z_iter)
        self.timings["z"] += time.perf_counter() - t0
        reason, its = self.snes.getConvergedReason(), self.snes.getIterationNumber()
        if reason <= 0 or not np.all(np.isfinite(self.z_iter.array)):
            raise SolveError(f"z solve did not converge (reason {reason}, {its} iterations)",
                             self.current_load)
        assembly.set_state(self.z_iter, self.zx)
        self.stats["z_newton"] += its
        return its

    # ---------------------------------------------------------------- one load step
    def _update_switch(self):
        """Re-evaluate the lagged compression switch; returns the number of cells that flipped."""
        old = self.switch.x.array.copy()
        self.switch.interpolate(self._switch_expr)
        return self.comm.allreduce(int(np.count_nonzero(old != self.switch.x.array)), op=MPI.SUM)

    def _solve_u(self, t, accel=None, rtol=None):
        """u at the current z. When a crack runs, one z update can open it further than Newton
        can follow from the last u; then the z update since the last converged u is halved (a
        convex combination, so within the bounds) and u retried, up to `max_z_halvings` times.
        The next z update of the step starts from the damping that worked (`_damping`), which
        doubles back towards 1 with each u solve that converges at once: a failed u solve
        costs 10–20 Newton iterations, and in a crack that runs at fixed load most full
        updates after a halving failed again. This only damps the fixed-point iteration; its
        fixed point is unchanged."""
        t0 = time.perf_counter()
        n = self.n_owned
        if self._damping < 1.0:
            self._damp_z(self._damping)
        budget = self.options.pass_newton
        if budget is not None and not self.comm.allreduce(
                bool(np.any(self.z.x.array[:n] != self.z_u.x.array[:n])), op=MPI.LOR):
            budget = None    # z as u last converged with (a new load): halving would not help
        try:
            for attempt in range(self.max_z_halvings + 1):
                try:
                    its = self.elastic.solve(t, rtol, budget if attempt < self.max_z_halvings else None)
                    self.z_u.x.array[:] = self.z.x.array
                    if attempt == 0:
                        self._damping = min(1.0, 2.0 * self._damping)
                    return its
                except SolveError as err:
                    step = self.comm.allreduce(float(np.abs(self.z.x.array[:n] - self.z_u.x.array[:n])
                                                     .max(initial=0.0)), op=MPI.MAX)
                    if attempt == self.max_z_halvings or step == 0.0:
                        raise
                    self._damp_z(0.5)
                    self.stats["z_halvings"] += 1
                    self._damping *= 0.5
                    log.debug("λ−1 = %.6g: u failed after a z update of %.3g (%s); halved", t, step, err)
                    if accel is not None:
                        accel.reset()
        finally:
            self.timings["u"] += time.perf_counter() - t0

    def _damp_z(self, w):
        """z ← z_u + w (z − z_u), 0 < w ≤ 1: a convex combination, so within the bounds."""
        self.z.x.array[:] = self.z_u.x.array + w * (self.z.x.array - self.z_u.x.array)
        self.z.x.scatter_forward()

    def _passes(self, t):
        """Staggered passes at load t until max|Δz| < tol_z; returns their number."""
        accel = Anderson(self.anderson_depth, self.comm) if self.acceleration == "anderson" else None
        self._damping = 1.0     # of the z updates (`_solve_u`), per step
        n = self.n_owned
        # the coupled Newton after `monolithic_after` passes, and as many after each success;
        # a failure doubles the wait (the iterate is far from its basin, as in a crack that
        # runs at fixed load, where every attempt fails and costs as much as passes)
        interval = self.monolithic_after
        next_try = interval
        loose = False   # this pass's u to u_rtol_passes only: the last pass changed z by much
        stalled = self.options.damage_control_after
        for k in range(1, self.max_passes + 1):
            self._check_budget(k, t)
            if stalled is not None and k > stalled:
                raise Unstable(f"the step to λ−1 = {t:.5g} took more than {stalled} staggered passes",
                               self.current_load, target=t)
            self.passes_used += 1
            u_its = self._solve_u(t, accel, self.options.u_rtol_passes if loose else None)
            self.stats["u_newton"] += u_its
            self._hold_broken()
            z_old = self.z.x.array.copy()
            z_its = self._solve_z()
            change = self.comm.allreduce(float(np.abs(self.z.x.array[:n] - z_old[:n]).max(initial=0.0)),
                                         op=MPI.MAX)
            if log.isEnabledFor(logging.DEBUG):
                i = int(np.argmax(np.abs(self.z.x.array[:n] - z_old[:n]))) if n else 0
                log.debug("λ−1 = %.6g pass %d: max|Δz| = %.3g at (%.4f, %.4f), min z = %.4f "
                          "(Newton u %d, z %d)", t, k, change, *self.coords[i], self.z.x.array.min(),
                          u_its, z_its)
            parts = self.broken_parts()         # gathered once per pass, used by all below
            self._attempt_extent = tuple(map(max, self._attempt_extent, self.broken_extent(parts=parts)))
            if self.on_pass is not None:
                self.on_pass(t, self._attempt_extent, k, parts)
            if change < self.tol_z and not loose:
                return k
            loose = self.options.u_rtol_passes is not None and change >= LOOSE_ABOVE * self.tol_z
            if self.monolithic is not None and k == next_try:
                if self._coupled_newton(t, k):
                    loose = False
                    interval = self.monolithic_after
                    next_try = k + interval
                    if accel is not None:
                        accel.reset()
                    continue
                interval *= 2
                next_try = k + interval
            if accel is not None:   # extrapolate the fixed point z = G(z), kept in bounds
                z_new = accel.update(z_old[:n], self.z.x.array[:n].copy())
                self.z.x.array[:n] = np.clip(z_new, 0.0, self.ub.array)
                self.z.x.scatter_forward()
        raise SolveError(f"staggered iterations did not converge in {self.max_passes} "
                         f"passes (last max|Δz| = {change:.2g})", self.current_load)

    def _check_budget(self, k, t):
        """Raise TimeLimit or PassLimit before pass k of the step to t if a bound is used up."""
        if self.deadline is not None and time.perf_counter() > self.deadline:
            raise TimeLimit(f"wall-time limit reached in pass {k} of the step to λ−1 = {t:.5g}",
                            self.current_load)
        if self.max_total_passes is not None and self.passes_used >= self.max_total_passes:
            raise PassLimit(f"{self.passes_used} staggered passes used, in pass {k} of the step to "
                            f"λ−1 = {t:.5g}", self.current_load)

    def _coupled_newton(self, t, k):
        """Try the monolithic Newton from the current iterate (after pass k); True when it
        converged (its state is kept: the next pass confirms it as the fixed point)."""
        its = self.monolithic.solve()
        log.debug("λ−1 = %.6g after pass %d: coupled Newton %s (%s)", t, k,
                  "converged" if its is not None else "failed", self.monolithic.last)
        return its is not None

    def solve(self, t):
        """One load step at t; returns the number of staggered passes. On failure u and z are
        restored and SolveError is raised."""
        z_start = self.z.x.array.copy()
        u_start = self.elastic.save()
        broken_before = self.broken_extent()
        self._attempt_extent = broken_before
        self._upper_bound()
        k = 0
        try:
            if self.switch_mode == "lagged":
                self._update_switch()
                for _ in range(self.max_switch_rounds):
                    k += self._passes(t)
                    flips = self._update_switch()
                    if not flips:
                        break
                    log.debug("λ−1 = %.6g: compression switch flipped in %d cells", t, flips)
                self.stats["switch_flips_left"] = self.stats.get("switch_flips_left", 0) + flips
            else:
                k = self._passes(t)
            if self.max_growth is not None:
                grown = max(a - b for a, b in zip(self.broken_extent(), broken_before))
                if grown > self.max_growth and t - self.current_load > 0:
                    raise SolveError(f"broken zone grew {grown:.3g} mm in one step "
                                     f"(max_growth {self.max_growth:g} mm)", self.current_load)
        except SolveError:
            self.failed_extent = tuple(map(max, self.failed_extent or (0.0, 0.0), self._attempt_extent))
            self._restore(u_start, z_start)
            raise
        self.elastic.solve(t)    # equilibrium at the final z (one or two Newton iterations)
        self.z_u.x.array[:] = self.z.x.array
        self.z_step = self.z.x.array.copy()
        self.failed_extent = None
        self.current_load = t
        self.last_iterations = k
        self.stats["passes"] += k
        return k

    def _restore(self, u_saved, z):
        """Back to a converged state: u (`elastic.save()`: u, its predictor history and the
        load) and z, which u was in equilibrium with."""
        self.z.x.array[:] = z
        self.z.x.scatter_forward()
        self.z_u.x.array[:] = z
        self.elastic.rollback(u_saved)

    def ramp(self, targets, on_target=None, **options):
        """Solve each load of `targets` with cut-backs (`solver.fem.loading.ramp`). When the
        stepping gives up, the reason adds what the last converged u looks like at its z
        (`solver.fem.diagnosis`: smallest det F, how singular the u Jacobian is and where)."""
        try:
            return loading.ramp(self, targets, on_target, deadline=self.deadline, **options)
        except Limit:
            raise
        except SolveError as err:
            from .diagnosis import explained

            raise explained(err, self.elastic) from None

    def crack_band(self, segments, core=None):
        """Initial crack as a phase field (array of z at the dofs) around the segments
        [(x0, y0, x1, y1)] (mm): z = 0 within `core` of them (default: the element size h of
        δ^ε, so that the first element row is broken, not just the line), then the optimal AT1
        profile 1 − (1 − d'/2ε)² over d' = d − core < 2ε."""
        eps = self.nuc.eps
        core = self.nuc.h if core is None else core
        d = np.clip(distance_to_segments(self.coords, segments) - core * (1.0 + 1e-9), 0.0, 2.0 * eps)
        return 1.0 - (1.0 - d / (2.0 * eps)) ** 2

    def set_z(self, z):
        """Start from the phase field z (dof array), held by irreversibility from here on."""
        self.z.x.array[:] = np.minimum(self.z.x.array, z)
        self.z.x.scatter_forward()
        self.z_u.x.array[:] = self.z.x.array
        self.z_step = self.z.x.array.copy()

    # ---------------------------------------------------------------- checkpoint
    def state(self):
        """Local arrays that determine the solver state after a completed step."""
        el = self.elastic
        return {"w": el.x.array.copy(), "z": self.z.x.array.copy(), "z_step": self.z_step.copy(),
                "r0": np.array(el._r0 if el._r0 is not None else np.nan),
                "passes_used": np.array(self.passes_used),
                **dict(zip(("keys_w", "keys_z"), self.dof_keys()))}

    def dof_keys(self):
        """(keys of the w dofs that `state()` saves, keys of the z dofs): int64 names of the
        dofs that do not depend on the partition (`solver.fem.dofkeys`)."""
        if self._keys is None:
            el = self.elastic
            self._keys = (dofkeys.state_keys(el.W, el.formulation == "mixed", len(el.x.array)),
                          dofkeys.state_keys(self.Vz, False, len(self.z.x.array)))
        return self._keys

    #: the arrays of a saved state (and of what a run saves beside it) over the w or the z dofs
    W_ARRAYS, Z_ARRAYS = ("w", "path_w"), ("z", "z_step", "damaged_at", "path_z")

    def localize(self, parts):
        """This rank's `state()` arrays from `parts`, the arrays saved by every rank of a run on
        this mesh, on any partition (a dict per rank). Raises KeyError if a dof of this rank is
        in none of them (another mesh), ValueError if they carry no keys and are not this rank's
        own (saved before the keys were)."""
        keys_w, keys_z = self.dof_keys()
        if any("keys_z" not in p for p in parts):
            own = parts[self.comm.rank] if len(parts) == self.comm.size else None
            if own is None or len(own["w"]) != len(keys_w) or len(own["z"]) != len(keys_z):
                raise ValueError("it was saved without dof keys, on another partition")
            return dict(own)
        out = {"keys_w": keys_w, "keys_z": keys_z}
        for name, value in parts[0].items():
            if name in self.W_ARRAYS:
                out[name] = dofkeys.localize(parts, "keys_w", name, keys_w)
            elif name in self.Z_ARRAYS:
                out[name] = dofkeys.localize(parts, "keys_z", name, keys_z)
            elif not name.startswith("keys_"):
                out[name] = value          # the same on every rank
        return out

    def restore(self, load, w, z, z_step, r0, passes_used=0, keys_w=None, keys_z=None):
        """Take up a `state()` of this rank saved at `load` (`localize` for a saved one)."""
        el = self.elastic
        el.rollback((w, [(load, w.copy())], load))
        el._r0 = None if np.isnan(r0) else float(r0)
        self.z.x.array[:] = z
        self.z.x.scatter_forward()
        self.z_u.x.array[:] = self.z.x.array
        self.z_step = z_step.copy()
        self.current_load = load
        self.passes_used = int(passes_used)

    def carried_fields(self, state=None):
        """The fields that another mesh's solver takes up (`carry_from`), of the current state
        or of `state` (a `state()` of this solver): {"u", "p" (None unless mixed), "z"}, copies
        on this mesh. Uses no PETSc object, so it works after `destroy` too."""
        el = self.elastic
        w, z = el.w.copy(), self.z.copy()
        if state is not None:
            w.x.array[: len(state["w"])] = state["w"]      # the owned dofs, then the ghosts
            w.x.scatter_forward()
            z.x.array[:] = state["z"]
        if el.formulation == "mixed":
            return {"u": w.sub(0).collapse(), "p": w.sub(1).collapse(), "z": z}
        return {"u": w, "p": None, "z": z}

    def coarse_vertices(self, h_max):
        """Mask over the z dofs: vertices of a cell longer than h_max (mm)."""
        mask = np.zeros(len(self.z.x.array), dtype=bool)
        mask[self._cell_dofs[self._cell_h > h_max].ravel()] = True
        return mask

    def carry_from(self, fields, load, passes_used=0):
        """Go on from a converged state at load `load` of a solver on another mesh of the same
        domain (`carried_fields`), interpolated at the nodes of this mesh (`transfer`); a band
        pre-crack set on this mesh stays (z is the smaller of the two). Collective. Returns
        False (and changes nothing) if a node lies outside the other mesh or the carried
        displacement inverts an element at a point where the material is not broken."""
        el = self.elastic
        w, z = el.w.copy(), self.z.copy()
        left = 0
        if el.formulation == "mixed":
            for i, name in enumerate(("u", "p")):
                left += transfer.carry(fields[name], w, *el.W.sub(i).collapse())
        else:
            left += transfer.carry(fields["u"], w)
        left += transfer.carry(fields["z"], z)
        if self.comm.allreduce(left, op=MPI.SUM):
            return False
        saved = el.x.array.copy(), self.z.x.array.copy()
        z_new = np.minimum(np.clip(z.x.array, 0.0, 1.0), self.z.x.array)
        self.restore(load, w.x.array[: len(el.x.array)].copy(), z_new, z_new, np.nan, passes_used)
        if el.material.positive_J and not el.min_jacobian() > 0.0:
            self.restore(0.0, saved[0], saved[1], saved[1], np.nan, passes_used)
            return False
        return True

    # ---------------------------------------------------------------- outputs
    def energies(self):
        """{"elastic", "dissipated"} of the model, N (per unit depth, N·mm/mm; N·mm per
        radian if axisymmetric)."""
        return {k: self.comm.allreduce(fem.assemble_scalar(f), op=MPI.SUM)
                for k, f in self.energy_forms.items()}

    def broken_parts(self, z=None):
        """(attached, elsewhere): masks over the owned z dofs of the broken points (z < 0.05) of
        the current z or the dof array z that hang together, through cells broken along an edge,
        with the pre-crack (`self.precrack` = (segments, touch): within touch mm of a segment
        [(x0, y0, x1, y1)]), and of the others: a crack nucleated away from it. Without
        `precrack` every broken point is attached. Collective (the broken points are gathered)."""
        zb = (self.z.x.array if z is None else z) < BROKEN
        n = self.n_owned
        if self.precrack is None:
            return zb[:n], np.zeros(n, dtype=bool)
        segments, touch = self.precrack
        cd = self._cell_dofs
        pairs = np.concatenate([cd[:, [i, j]][zb[cd[:, i]] & zb[cd[:, j]]]
                                for i, j in ((0, 1), (1, 2), (2, 0))])
        mine = np.flatnonzero(zb)
        # points are matched across ranks by their coordinates (the same mesh file on all)
        xy = np.concatenate(self.comm.allgather(self.coords[mine]))
        if len(xy) == 0:
            return zb[:n], np.zeros(n, dtype=bool)
        ends = np.concatenate(self.comm.allgather(self.coords[pairs.reshape(-1)].reshape(-1, 2, 2)))
        keys, index = np.unique(np.round(np.concatenate([xy, ends.reshape(-1, 2)]) * 1e9).astype(np.int64),
                                axis=0, return_inverse=True)
        index = index.reshape(-1)
        attached = connected_to(keys, index[len(xy):].reshape(-1, 2),
                                distance_to_segments(keys / 1e9, segments) <= touch)
        owned_broken = zb[:n]
        at = np.zeros(n, dtype=bool)
        rows = np.searchsorted(mine, np.flatnonzero(owned_broken)) + self._offset(len(mine))
        at[owned_broken] = attached[index[rows]]
        return at, owned_broken & ~at

    def _offset(self, count):
        """Where this rank's rows start in an allgather of `count` rows per rank."""
        return sum(self.comm.allgather(count)[: self.comm.rank])

    def broken_elsewhere(self, h_max=None, parts=None):
        """The broken points not attached to the pre-crack (`broken_parts`, or the given
        `parts` of the current z; with h_max (mm) only those whose cells are all at most h_max
        long): {"x", "y" (the centre of their bounding box, mm), "size_x", "size_y" (its sides,
        mm)}, or None when there are none."""
        where = (self.broken_parts() if parts is None else parts)[1].copy()
        if h_max is not None:
            where &= self._node_h[: self.n_owned] <= h_max
        X = self.coords[: self.n_owned][where]
        lo = [self.comm.allreduce(float(X[:, i].min(initial=np.inf)), op=MPI.MIN) for i in (0, 1)]
        hi = [self.comm.allreduce(float(X[:, i].max(initial=-np.inf)), op=MPI.MAX) for i in (0, 1)]
        if hi[0] < lo[0]:
            return None
        return {"x": 0.5 * (lo[0] + hi[0]), "y": 0.5 * (lo[1] + hi[1]),
                "size_x": hi[0] - lo[0], "size_y": hi[1] - lo[1]}

    def broken_extent(self, origin=None, z=None, h_max=None, parts=None):
        """(extent along x, extent along y) of the broken zone z < 0.05 attached to the
        pre-crack (`broken_parts`), mm (0 when nothing is broken), of the current z or of the
        dof array z: its reach from `origin` (default: the solver's), or, when the solver has no
        origin (no pre-crack), its size max − min. With h_max (mm): only of the points whose
        cells are all at most h_max long. `parts`: broken_parts of the current z, if known."""
        origin = self.origin if origin is None else origin
        zb = (self.broken_parts(z) if parts is None else parts)[0].copy()
        if h_max is not None:
            zb &= self._node_h[: self.n_owned] <= h_max
        X = self.coords[: self.n_owned][zb]
        if origin is None:
            ext = []
            for i in (0, 1):
                hi = self.comm.allreduce(float(X[:, i].max(initial=-np.inf)), op=MPI.MAX)
                lo = self.comm.allreduce(float(X[:, i].min(initial=np.inf)), op=MPI.MIN)
                ext.append(hi - lo if hi >= lo else 0.0)
            return tuple(ext)
        d = np.abs(X - np.asarray(origin)[None, :])
        ex = float(d[:, 0].max()) if d.size else 0.0
        ey = float(d[:, 1].max()) if d.size else 0.0
        return (self.comm.allreduce(ex, op=MPI.MAX), self.comm.allreduce(ey, op=MPI.MAX))

    def broken_cell_size(self, below=BROKEN):
        """(h, x, y): the longest edge (mm) among the cells with a broken vertex (z < `below`,
        by default 0.05) and the centre of that cell (mm); (0, nan, nan) when there is none."""
        broken = (self.z.x.array[self._cell_dofs] < below).any(axis=1)
        local = (0.0, np.nan, np.nan)
        if broken.any():
            i = np.flatnonzero(broken)[np.argmax(self._cell_h[broken])]
            local = (float(self._cell_h[i]), *map(float, self.coords[self._cell_dofs[i]].mean(axis=0)))
        return max(self.comm.allgather(local), key=lambda v: v[0])

    def damaged_cells(self, below, longer_than=0.0):
        """Vertex coordinates (n, 3, 2), mm, of the owned cells longer than `longer_than` (mm)
        with a vertex where z < below."""
        damaged = (self.z.x.array[self._cell_dofs] < below).any(axis=1) & (self._cell_h > longer_than)
        return self.coords[self._cell_dofs[damaged]]

    def snapshot(self):
        """z and u at the P1 nodes of a serial run: {X (n, 2) mm, u (n, 2) mm, z (n,), tri (m, 3)}
        (what the z pictures draw)."""
        V = self.Vz
        n_cells = V.mesh.topology.index_map(2).size_local
        tri = np.array([V.dofmap.cell_dofs(c) for c in range(n_cells)])
        V1 = C.functionspace(V.mesh, "Lagrange", 1, (2,))
        u1 = fem.Function(V1)
        u1.interpolate(self.elastic.displacement())
        return {"X": V.tabulate_dof_coordinates()[:, :2], "u": u1.x.array.reshape(-1, 2).copy(),
                "z": self.z.x.array.copy(), "tri": tri}

    def min_z(self):
        return self.comm.allreduce(float(self.z.x.array[: self.n_owned].min()), op=MPI.MIN)

    def min_z_point(self):
        """(x, y) in mm where z is smallest (where a crack nucleates)."""
        zo = self.z.x.array[: self.n_owned]
        i = int(np.argmin(zo)) if len(zo) else 0
        local = (float(zo[i]), *map(float, self.coords[i])) if len(zo) else (np.inf, 0.0, 0.0)
        return min(self.comm.allgather(local))[1:]

    def destroy(self):
        for obj in (self.snes, self.A, self.b, self.z_iter, self.lb, self.ub):
            obj.destroy()
        if self.monolithic is not None:
            self.monolithic.destroy()
        self.elastic.destroy()
