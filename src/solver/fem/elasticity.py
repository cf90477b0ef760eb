"""Finite-strain hyperelasticity, plane strain or axisymmetric, on a 2D mesh with named boundaries.

Formulations (docs/theory.md, "Near-incompressibility"):

* ``"mixed"``: Taylor–Hood P2/P1 u–p with the perturbed Lagrangian
  L(u, p) = ∫ [𝒲(I1) − μ ln J + p(J − 1) − p²/(2κ)] dX, locking-free as ν → 1/2;
* ``"p1"``, ``"p2"``: displacement only, kept to show what locking costs.

Loads are driven by one scalar load parameter t: every Dirichlet value is ``value + per_load·t``
(mm) and every traction is ``per_load·t`` (MPa, nominal). The nonlinear problem is solved by
PETSc SNES (Newton with a line search, backtracking by default; a secant one is retried with
backtracking after an inverted trial state; MUMPS LDLᵀ); matrices, vectors and the solver are
created once and reused. A step that does not converge raises `SolveError` after the state is
restored; `ramp` cuts the step back and records the reason when it finally gives up.

Axisymmetric (``axisymmetric=True``): x is the radius r ≥ 0, y the axial coordinate z, and
the third principal stretch is the hoop stretch λ_θ = 1 + u_r/r instead of plane strain's 1.
The integrals are per radian, Π = ∫ W r dr dz − ∫ T·u r dS: energies and reactions are per
radian, the total (axial) force is 2π × reaction. The axis x = 0 needs u_r = 0 (Dirichlet).
"""

import time

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc

import dolfinx.fem as fem
import dolfinx.fem.petsc as fpetsc

from ..errors import InputError, Limit, SolveError
from . import assembly, loading
from . import compat as C
from .admissibility import InversionCheck

FORMULATIONS = ("mixed", "p1", "p2")
PREDICTORS = ("secant", "none")   # where Newton starts at a new load (HyperelasticSolver)


class WeightedMeasure:
    """A UFL measure with a weight w: ``f * m`` is ∫ f·w dm, and ``m(tag)`` keeps the weight
    (the axisymmetric r dr dz). UFL hands ``f * m`` to ``__rmul__`` since m is no UFL type."""

    def __init__(self, measure, weight):
        self.measure, self.weight = measure, weight

    def __call__(self, *args, **kwargs):
        return WeightedMeasure(self.measure(*args, **kwargs), self.weight)

    def __rmul__(self, integrand):
        return (integrand * self.weight) * self.measure


#: a reused Jacobian (`reuse_jacobian`) is assembled and factored afresh for the next Newton
#: iteration once an iteration has reduced |F| by less than this factor
#: (0.1 took less time than 0.3 or 0.5 where a crack runs at fixed load: docs/phasefield.md)
REUSE_CONTRACTION = 0.1
STALL_ITERATIONS = 10   # Newton gives up after this many iterations without a new best |F|
# |F| within this factor of the round-off floor estimate counts as converged: the estimate is
# one sample of the rounding of the state, while assembling F rounds every quadrature term as
# well (the stagnation level measured near a tip at large stretch lay 0.1–3 times the sample)
FLOOR_FACTOR = 10.0
#: line searches a solve is retried with, from its start and in turn, after its own line search
#: met an inverted trial state (|F| = inf), which neither the secant (l2) nor the critical-point
#: (cp) search can step back from: (type, damping = first trial step, stats key). First the
#: secant search from half steps; backtracking on |F| last, since |F| is a poor merit function
#: near a crack tip at ν → 1/2 (the full step that reduces the error often raises |F|): it took
#: steps of about 0.01 and half of all u Newton iterations in the Fig. 3(a) run at h = ε/5 with cp
#: (docs/robustness.md). A retry other than the last that met an inverted state too is skipped
#: in the later solves at the same load: there it met one again in nearly every solve of the
#: Fig. 2(c) vertical-only run with η = 3e-3 (333 of 336)
INVERTED_RETRIES = (("l2", 0.5, "half_step_retries"), ("bt", 1.0, "backtrack_retries"))


class HyperelasticSolver:
    """Stationary point of Π(u[, p]) = ∫ W dX − ∫ T·u dS under Dirichlet conditions.

    `degradation` = (g_iso, g_vol) multiplies the two parts of W (UFL expressions, e.g. of a
    phase field that the caller updates between solves); `tension_only`, `ln_floor`: see
    `materials.Material.energy`. `inversion_mask`: a UFL expression; det F ≤ 0 is rejected
    only at quadrature points where it is > 0 (e.g. where the material is not broken).
    `linesearch`: PETSc's Newton line search (bt: backtracking on |F|; l2: secant on |F|²).
    `floor_factor`: |F| within this factor of the state's round-off floor counts as converged
    (`_roundoff_floor`; 0 turns it off). `predictor`: where Newton starts a solve at a new load:
    "secant" (extrapolated from the last two converged states) or "none" (the last converged
    state; Newton's first step, lifted to the new boundary values, is then the tangent predictor).

    `axisymmetric`: x = r, y = z (see the module docstring); then `hoop` is λ_θ = 1 + u_r/r
    (else None: plane strain), `dx` and `ds` are weighted by r, and energies and reactions
    are per radian (total axial force = 2π × reaction)."""

    def __init__(self, domain, material, formulation="mixed", dirichlet=(), tractions=(),
                 quadrature_degree=None, rtol=1e-10, atol=1e-10, max_iterations=25,
                 petsc_prefix="hyper_", degradation=(1.0, 1.0), tension_only=False,
                 ln_floor=None, inversion_mask=None, axisymmetric=False, linesearch="bt",
                 floor_factor=FLOOR_FACTOR, predictor="secant", reuse_jacobian=False):
        if formulation not in FORMULATIONS:
            raise InputError("formulation", formulation, f"must be one of {FORMULATIONS}")
        if predictor not in PREDICTORS:
            raise InputError("predictor", predictor, f"must be one of {PREDICTORS}")
        self.predictor = predictor
        self.reuse_jacobian = bool(reuse_jacobian)
        self.domain, self.material, self.formulation = domain, material, formulation
        self.axisymmetric = bool(axisymmetric)
        msh = domain.mesh
        self.comm = msh.comm
        if self.axisymmetric:
            r_min = self.comm.allreduce(float(msh.geometry.x[:, 0].min(initial=np.inf)), op=MPI.MIN)
            if r_min < -1e-12:
                raise InputError("axisymmetric", axisymmetric, f"the mesh must lie in x = r >= 0 "
                                 f"(its smallest x is {r_min:.3g} mm)")
        if formulation == "mixed":
            self.W = C.mixed_functionspace(msh, [("Lagrange", 2, (2,)), ("Lagrange", 1, None)])
            self.V = self.W.sub(0)
        else:
            self.W = C.functionspace(msh, "Lagrange", 1 if formulation == "p1" else 2, (2,))
            self.V = self.W
        degree = 2 if formulation == "p1" else 4
        self.quadrature_degree = quadrature_degree or degree
        self.dx = ufl.dx(domain=msh, metadata={"quadrature_degree": self.quadrature_degree})
        self.ds = ufl.Measure("ds", domain=msh, subdomain_data=domain.facet_tags,
                              metadata={"quadrature_degree": self.quadrature_degree})

        self.w = fem.Function(self.W, name="state")
        if formulation == "mixed":
            self.u, self.p = ufl.split(self.w)
        else:
            self.u, self.p = self.w, None
        self.load = fem.Constant(msh, PETSc.ScalarType(0.0))
        self.hoop = None
        if self.axisymmetric:
            r = ufl.SpatialCoordinate(msh)[0]
            self.hoop = 1.0 + self.u[0] / r          # λ_θ; r > 0 at every quadrature point
            self.dx, self.ds = WeightedMeasure(self.dx, r), WeightedMeasure(self.ds, r)

        # energy, residual, Jacobian: the math as in docs/theory.md
        self.F = ufl.variable(ufl.Identity(2) + ufl.grad(self.u))
        self.W_density = material.energy(self.F, self.p, degradation=degradation,
                                         tension_only=tension_only, ln_floor=ln_floor,
                                         hoop=self.hoop)
        self.inversion = InversionCheck(msh, self.F, self.quadrature_degree, self.hoop, inversion_mask)
        self.P = ufl.diff(self.W_density, self.F)
        external = 0
        for tr in tractions:
            domain.facets(tr.boundary)  # validates the name
            tag = domain.names[tr.boundary][1]
            T = ufl.as_vector([PETSc.ScalarType(c) for c in tr.per_load])
            external = external + self.load * ufl.dot(T, self.u) * self.ds(tag)
        self.Pi = self.W_density * self.dx - external
        test, trial = ufl.TestFunction(self.W), ufl.TrialFunction(self.W)
        self.residual = ufl.derivative(self.Pi, self.w, test)
        self.residual_form = fem.form(self.residual)
        self.jacobian_form = fem.form(ufl.derivative(self.residual, self.w, trial))
        self.energy_form = fem.form(self.Pi)

        self.bcs, self._bc_dofs, self._bc_values = [], {}, []
        for spec in dirichlet:
            comps = range(2) if spec.component is None else [spec.component]
            for c in comps:
                sub = self.V.sub(c)
                dofs = fem.locate_dofs_topological(sub, 1, domain.facets(spec.boundary))
                g = fem.Constant(msh, PETSc.ScalarType(spec.value))
                self.bcs.append(fem.dirichletbc(g, dofs, sub))
                self._bc_values.append((g, spec))
                key = (spec.boundary, c)
                self._bc_dofs[key] = np.concatenate([self._bc_dofs.get(key, []), dofs]).astype(np.int32)

        self.A = fpetsc.create_matrix(self.jacobian_form)
        self.b = fpetsc.create_vector(self.residual_form)
        self.x = C.petsc_vec(self.w)
        # SNES iterates on its own vector: the line search evaluates trial points, which are
        # copied into the state Function, and must not overwrite the iterate itself
        self.x_snes = self.x.copy()
        # the Jacobian is a Hessian (symmetric, indefinite for u–p): MUMPS LDLᵀ is ~25 %
        # faster than LU here with identical results
        self.snes = assembly.make_snes(
            self.comm, petsc_prefix,
            {"snes_type": "newtonls", "snes_linesearch_type": linesearch, "ksp_type": "preonly",
             "pc_type": "cholesky", "pc_factor_mat_solver_type": "mumps"},
            self._assemble_residual, self.b, self._jacobian_callback, self.A)
        self.snes.setTolerances(rtol=rtol, atol=atol, stol=0.0, max_it=max_iterations)
        self.snes.setConvergenceTest(self._converged)

        self.timings = {"residual": 0.0, "jacobian": 0.0, "solve": 0.0, "steps": 0}
        self._prefix = petsc_prefix
        # the line search the options gave (the user's, else `linesearch`)
        self.linesearch = PETSc.Options().getString(petsc_prefix + "snes_linesearch_type", linesearch)
        self._damping = PETSc.Options().getReal(petsc_prefix + "snes_linesearch_damping", 1.0)
        # steps whose |F| ended at the round-off floor, solves retried after an inverted trial
        # state (INVERTED_RETRIES) and solves that started from a state inverted at unmasked points
        self.stats = {"floor_accepts": 0, "half_step_retries": 0, "backtrack_retries": 0,
                      "inverted_starts": 0, "jacobians": 0}
        self._failed_retries = (None, set())   # (load, retries that met an inverted state there)
        self._refresh = True     # the next Newton iteration assembles and factors K afresh
        self._f_last = None      # |F| of the last iterate (the contraction of the reused K)
        self.floor_factor = float(floor_factor)      # 0: the round-off floor is not accepted
        self._floor = 0.0
        self._delta, self._Ad = self.A.createVecRight(), self.A.createVecLeft()
        self._history = []    # last two converged (load, state) for the secant predictor
        self._r0 = None
        self.current_load = 0.0

    # ---------------------------------------------------------------- PETSc callbacks
    def _assemble_residual(self, snes, x, b):
        t0 = time.perf_counter()
        assembly.set_state(x, self.x)
        self._min_J = self.min_jacobian() if self.material.positive_J else np.inf
        if self._min_J <= 0.0:
            # outside the domain of W (ln J): an infinite residual makes the line search
            # backtrack instead of accepting an inverted state
            b.set(np.inf)
            self.timings["residual"] += time.perf_counter() - t0
            return
        assembly.residual(b, self.residual_form, self.jacobian_form, self.bcs, self.x)
        self.timings["residual"] += time.perf_counter() - t0

    def _jacobian_callback(self, snes, x, A, P):
        """K for this Newton iteration. With `reuse_jacobian`, the K assembled and factored last
        (possibly in an earlier solve) is kept while Newton's |F| still falls by REUSE_CONTRACTION
        per iteration: a modified Newton, which converges to the same tolerance. Staggered
        phase-field passes solve at nearly the same state again and again, and the
        factorization is most of an iteration's cost (PETSc refactors only a changed matrix)."""
        if self.reuse_jacobian and not self._refresh:
            t0 = time.perf_counter()
            self._floor = self._roundoff_floor(A, x)
            self.timings["jacobian"] += time.perf_counter() - t0
            return
        self._assemble_jacobian(snes, x, A, P)
        self._refresh = False
        self.stats["jacobians"] += 1

    def _assemble_jacobian(self, snes, x, A, P):
        t0 = time.perf_counter()
        assembly.set_state(x, self.x)
        assembly.jacobian(A, self.jacobian_form, self.bcs)
        self._floor = self._roundoff_floor(A, x)
        self.timings["jacobian"] += time.perf_counter() - t0

    def _roundoff_floor(self, A, x):
        """|F| that rounding the state x to double precision alone can cause: |A δ| with
        δ_i = ε·|x_i|·s_i, ε the machine epsilon and s_i = ±1 a fixed sign per global dof
        (so the estimate does not depend on the partition). Newton cannot bring the residual
        below this; near a crack tip at large stretch it exceeds atol·|F| of the first step
        (the pressure there is large), and demanding less made the line search fail on a
        converged state (docs/robustness.md, "Newton's convergence test")."""
        d = self._delta
        lo, _ = d.getOwnershipRange()
        g = np.arange(lo, lo + d.getLocalSize(), dtype=np.uint64)
        sign = 1.0 - 2.0 * (((g * np.uint64(2654435761)) >> np.uint64(15)) & np.uint64(1)).astype(float)
        d.array[:] = np.finfo(float).eps * np.abs(x.array_r) * sign   # x is read-locked here
        A.mult(d, self._Ad)
        return self._Ad.norm()

    def _converged(self, snes, it, norms):
        """Converged when |F| <= rtol·|F_0| of this step, or <= atol·|F| of the very first
        step (the residual scale of the problem: the predictor makes |F_0| small already), or
        <= the round-off floor of the state (`_roundoff_floor`), below which no iteration can
        go. Diverged after max_it, or after STALL_ITERATIONS without a new smallest |F|."""
        xnorm, gnorm, fnorm = norms
        if not np.isfinite(fnorm):
            return PETSc.SNES.ConvergedReason.DIVERGED_FNORM_NAN
        rtol, atol, _, max_it = snes.getTolerances()
        if it == 0:
            self._f0 = fnorm
            self._best = (fnorm, 0)
            if self._r0 is None:
                self._r0 = fnorm if fnorm > 0 else 1.0
        elif fnorm < self._best[0]:
            self._best = (fnorm, it)
        if it > 0 and not fnorm <= REUSE_CONTRACTION * self._f_last:
            self._refresh = True
        self._f_last = fnorm
        if fnorm <= atol * self._r0 or (it > 0 and fnorm <= rtol * self._f0):
            return PETSc.SNES.ConvergedReason.CONVERGED_FNORM_ABS
        if it > 0 and fnorm <= self.floor_factor * self._floor:
            # at the round-off floor of the state: Newton cannot reduce |F| further
            self.stats["floor_accepts"] += 1
            return PETSc.SNES.ConvergedReason.CONVERGED_FNORM_ABS
        if it > 0 and gnorm <= 1e-13 * xnorm:   # round-off floor: Newton cannot move x
            return PETSc.SNES.ConvergedReason.CONVERGED_SNORM_RELATIVE
        if it >= max_it:
            return PETSc.SNES.ConvergedReason.DIVERGED_MAX_IT
        if it - self._best[1] >= STALL_ITERATIONS:
            # no iterate in the last STALL_ITERATIONS beat the best |F|: Newton has lost its way
            # (seen after a z update where the l2 line search accepted ever larger |F|), so give
            # up now instead of at max_it and let the caller cut back
            return PETSc.SNES.ConvergedReason.DIVERGED_DTOL
        return PETSc.SNES.ConvergedReason.ITERATING

    # ---------------------------------------------------------------- solving
    def set_load(self, t):
        self.load.value = t
        for g, spec in self._bc_values:
            g.value = spec.value + spec.per_load * t

    def _predict(self, t):
        """Secant predictor from the last two converged states (it meets the new boundary
        values, which are linear in t). With predictor "none", or without history, Newton
        starts from the last converged state and its lifted first step is the tangent
        predictor."""
        if self.predictor == "secant" and len(self._history) == 2:
            (t0, x0), (t1, x1) = self._history
            if t1 != t0:
                s = (t - t1) / (t1 - t0)
                for _ in range(4):   # an extrapolation that inverts elements is scaled back
                    self.x.array[:] = x1 + s * (x1 - x0)
                    self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
                    if not self.material.positive_J or self.min_jacobian() > 0.0:
                        return
                    s *= 0.25
                self.x.array[:] = x1
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)

    def _set_linesearch(self, kind, damping):
        # through the options database: petsc4py 3.18 has no SNES.getLineSearch; the damping
        # is set with every switch, so that a retry's damping does not stay for the next solve
        assembly.set_options(self.snes, self._prefix, {"snes_linesearch_type": kind,
                                                       "snes_linesearch_damping": damping})

    def _newton(self):
        """Newton from the current state; returns (converged reason, iterations)."""
        with np.errstate(all="ignore"):
            self.x.copy(self.x_snes)
            self.snes.solve(None, self.x_snes)
            assembly.set_state(self.x_snes, self.x)
        return self.snes.getConvergedReason(), self.snes.getIterationNumber()

    def solve(self, t, rtol=None, max_it=None):
        """Solve at load t starting from the last converged state; returns Newton iterations.
        `rtol`, `max_it`: this solve's relative tolerance on |F| (the absolute and round-off
        tests stay) and iteration budget, if looser or smaller than the solver's. On failure
        the last converged state is restored and SolveError is raised."""
        if rtol is not None or max_it is not None:
            tolerances = self.snes.getTolerances()
            r, a, s, m = tolerances
            self.snes.setTolerances(r if rtol is None else max(rtol, r), a, s,
                                    m if max_it is None else min(max_it, m))
            try:
                return self.solve(t)
            finally:
                self.snes.setTolerances(*tolerances)
        saved = self.x.array.copy()
        self.set_load(t)
        self.inversion.exempt = None       # the predictor checks every unmasked point
        self._predict(t)
        if self.material.positive_J and self.inversion.exempt_inverted():
            self.stats["inverted_starts"] += 1
        start = self.x.array.copy()
        t0 = time.perf_counter()
        reason, its = self._newton()
        if self._failed_retries[0] != t:
            self._failed_retries = (t, set())
        failed = self._failed_retries[1]
        for kind, damping, key in INVERTED_RETRIES if self.linesearch != "bt" else ():
            if reason != PETSc.SNES.ConvergedReason.DIVERGED_FNORM_NAN:
                break
            if key in failed:
                continue
            self.x.array[:] = start
            self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
            self._set_linesearch(kind, damping)
            self._refresh = True
            try:
                reason, extra = self._newton()
                its += extra
            finally:
                self._set_linesearch(self.linesearch, self._damping)
            self.stats[key] += 1
            if reason == PETSc.SNES.ConvergedReason.DIVERGED_FNORM_NAN and key != INVERTED_RETRIES[-1][2]:
                failed.add(key)
        self.timings["solve"] += time.perf_counter() - t0
        # the residual at the returned state was evaluated last, with its min det F
        min_J = self._min_J
        self.inversion.exempt = None
        ok = reason > 0 and np.all(np.isfinite(self.x.array)) and min_J > 0
        if not ok:
            self._refresh = True
            self.x.array[:] = saved
            self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
            self.set_load(self.current_load)
            if reason > 0 and not min_J > 0:
                why = f"Newton converged to an inverted state (min det F = {min_J:.3g})"
            else:
                what = (f"no new smallest |F| in the last {STALL_ITERATIONS}"
                        if reason == PETSc.SNES.ConvergedReason.DIVERGED_DTOL else _reason_name(reason))
                why = f"Newton did not converge ({what}, {its} iterations)"
                if not min_J > 0:
                    why += f"; its last trial state was inverted (min det F = {min_J:.3g})"
            raise SolveError(why, last_load=self.current_load)
        self.accept(t)
        self.timings["steps"] += 1
        self.last_iterations = its
        return its

    def accept(self, t):
        """Take the current state as the converged one at load t: the secant predictor of the
        next solve starts from it (a solver that sets w itself, e.g. the coupled Newton, calls
        this, or the next solve would start from the state before it)."""
        self.current_load = t
        if self._history and self._history[-1][0] == t:   # re-solve at the same load
            self._history = self._history[:-1]
        self._history = (self._history + [(t, self.x.array.copy())])[-2:]

    def save(self):
        """The converged state (to `rollback` to after a failed outer iteration)."""
        return self.x.array.copy(), list(self._history), self.current_load

    def rollback(self, saved):
        x, history, load = saved
        self.x.array[:] = x
        self.x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)
        self._history, self.current_load = list(history), load
        self.set_load(load)

    def ramp(self, targets, on_target=None, **options):
        """Solve at each load of `targets` with cut-backs: see `solver.fem.loading.ramp`. When
        the stepping gives up, the reason says what the last converged state looks like
        (`solver.fem.diagnosis`: smallest det F, singularity of the Jacobian; also as the
        error's `evidence`)."""
        try:
            return loading.ramp(self, targets, on_target, **options)
        except Limit:
            raise
        except SolveError as err:
            from .diagnosis import explained

            raise explained(err, self) from None

    # ---------------------------------------------------------------- outputs
    def reaction(self, boundary, component):
        """Reaction force per unit depth (N/mm), or per radian if axisymmetric (N; the total
        force is 2π × this), on `boundary` in direction `component`, in this model (no
        symmetry factor): the sum of the unconstrained residual over the constrained dofs,
        i.e. the consistent nodal reaction."""
        dofs = self._bc_dofs.get((boundary, component))
        if dofs is None:
            raise InputError("reaction boundary", (boundary, component),
                             f"only Dirichlet boundaries have reactions: {sorted(self._bc_dofs)}")
        r = fpetsc.assemble_vector(self.residual_form)
        r.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        n_owned = self.W.dofmap.index_map.size_local * self.W.dofmap.index_map_bs
        owned = np.unique(dofs[dofs < n_owned])
        local = float(np.sum(r.array[owned]))
        r.destroy()
        return self.comm.allreduce(local, op=MPI.SUM)

    def energy(self):
        """Π of the model (N·mm/mm = N, per unit depth; N·mm per radian if axisymmetric)."""
        return self.comm.allreduce(fem.assemble_scalar(self.energy_form), op=MPI.SUM)

    def min_jacobian(self):
        """Smallest J = det F (· λ_θ if axisymmetric: the 3D J) over the quadrature points of
        the forms, among those where `inversion_mask` > 0 if one is set (`admissibility`)."""
        return self.inversion.minimum()

    def displacement(self):
        """The displacement as a collapsed Function (for output)."""
        if self.formulation == "mixed":
            return self.w.sub(0).collapse()
        return self.w

    def pressure(self):
        """The pressure p (MPa) of the mixed formulation as a collapsed Function, else None."""
        return self.w.sub(1).collapse() if self.formulation == "mixed" else None

    def num_dofs(self):
        im = self.W.dofmap.index_map
        return im.size_global * self.W.dofmap.index_map_bs

    def destroy(self):
        for obj in (self.snes, self.A, self.b, self.x_snes, self._delta, self._Ad):
            obj.destroy()


def _reason_name(reason):
    names = {v: k for k, v in vars(PETSc.SNES.ConvergedReason).items() if isinstance(v, int)}
    return names.get(reason, str(reason))
