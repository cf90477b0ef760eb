"""Newton on u[, p] and z together, for a load step whose staggered passes crawl.

When a crack runs at fixed load, alternate minimisation advances it about one element per pass:
each z solve sees the u of the last pass only. The monolithic Newton solves the coupled
equations R_u(w, z) = 0 (equilibrium, w = u or (u, p)) and R_z(w, z) = 0 (the z-equation) at
once, with z ∈ [0, z_upper] by PETSc's reduced-space active-set Newton (`vinewtonrsls`) and the
Jacobian

    [ ∂R_u/∂w  ∂R_u/∂z ]
    [ ∂R_z/∂w  ∂R_z/∂z ]

by UFL (not symmetric: the nucleation term of the z-equation is not the derivative of an
energy). It solves the same equations as the staggered passes, so a converged monolithic state
is their fixed point; the caller confirms it with one more staggered pass. The z-equation's
undegraded pressure uses z itself (the staggered solver holds the z of the last u solve, z_u,
there; at the fixed point they are equal).

Newton takes full steps, shortened only where a full step would invert an element
(`_admissible_step`): the norm of the coupled residual mixes forces with the z-equation and is
no merit function, and a backtracking search on it crawled (docs/phasefield.md, "Model and
solution"). Where the broken zone grows stably this converges in a few iterations; where a crack
runs at fixed load the run-out state lies outside Newton's basin and the attempt fails.
"""

import time

import numpy as np
import ufl
from petsc4py import PETSc

import dolfinx.fem as fem
import dolfinx.fem.petsc as fpetsc

from . import assembly
from . import compat as C


class MonolithicNewton:
    """The coupled Newton of the staggered solver `pf` (a PhaseFieldSolver), on its own
    Functions: `solve()` starts from pf's current u and z and, when it converges, leaves the
    converged state in them; otherwise it restores them. Bounds: 0 ≤ z ≤ pf.ub (the step's
    irreversibility bound, as the z solve of the passes uses it)."""

    def __init__(self, pf, max_iterations=15, rtol=1e-9, prefix="pf_mono_"):
        self.pf = pf
        el = pf.elastic
        self.el = el
        Ru = el.residual
        Rz = ufl.replace(pf.R, {pf.z_u: pf.z})
        dw, dz = ufl.TrialFunction(el.W), ufl.TrialFunction(pf.Vz)
        self.L = [el.residual_form, fem.form(Rz)]
        self.a = [[el.jacobian_form, fem.form(ufl.derivative(Ru, pf.z, dz))],
                  [fem.form(ufl.derivative(Rz, el.w, dw)), fem.form(ufl.derivative(Rz, pf.z, dz))]]
        self.bcs = list(el.bcs) + list(pf.bcs_z)
        self.A = fpetsc.create_matrix_block(self.a)
        self.b = fpetsc.create_vector_block(self.L)
        self.x = self.b.duplicate()
        self.lb, self.ub = self.b.duplicate(), self.b.duplicate()
        self.nw = el.W.dofmap.index_map.size_local * el.W.dofmap.index_map_bs
        self.nz = pf.n_owned
        self.lb.array[: self.nw] = PETSc.NINFINITY
        self.ub.array[: self.nw] = PETSc.INFINITY
        self.lb.array[self.nw:] = 0.0
        self.snes = assembly.make_snes(
            pf.comm, prefix, {"snes_type": "vinewtonrsls", "snes_linesearch_type": "basic",
                              "ksp_type": "preonly", "pc_type": "lu",
                              "pc_factor_mat_solver_type": "mumps"},
            self._residual, self.b, self._jacobian, self.A)
        self.snes.setLineSearchPreCheck(self._admissible_step)
        self._trial = self.b.duplicate()
        self.rtol, self.max_iterations = rtol, max_iterations
        self.stats = {"attempts": 0, "converged": 0, "iterations": 0}
        self.time = 0.0

    # ---------------------------------------------------------------- state
    def _pack(self):
        self.x.array[: self.nw] = self.el.w.x.array[: self.nw]
        self.x.array[self.nw:] = self.pf.z.x.array[: self.nz]

    def _unpack(self, x):
        xa = x.array_r
        self.el.w.x.array[: self.nw] = xa[: self.nw]
        self.el.w.x.scatter_forward()
        self.pf.z.x.array[: self.nz] = xa[self.nw:]
        self.pf.z.x.scatter_forward()
        self.pf.z_u.x.array[:] = self.pf.z.x.array

    # ---------------------------------------------------------------- PETSc callbacks
    def _residual(self, snes, x, b):
        self._unpack(x)
        self._min_J = self.el.min_jacobian() if self.el.material.positive_J else np.inf
        if self._min_J <= 0.0:
            b.set(np.inf)     # outside W's domain: the line search backtracks
            return
        x.ghostUpdate(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)   # lifting reads ghosts
        with b.localForm() as bl:
            bl.set(0.0)
        # rows of Dirichlet dofs = x − g, as in the staggered solves (assembly.residual)
        fpetsc.assemble_vector_block(b, self.L, self.a, bcs=self.bcs, x0=x, **{C.SCALE_KW: -1.0})

    def _jacobian(self, snes, x, A, P):
        self._unpack(x)
        A.zeroEntries()
        fpetsc.assemble_matrix_block(A, self.a, bcs=self.bcs)
        A.assemble()

    def _admissible_step(self, x, y):
        """Line-search pre-check (why full steps: module docstring): the full Newton step
        (x − y, z projected into its bounds), or the longest of its halvings (down to 2⁻¹⁰) whose
        state is admissible (det F > 0 where the material is intact). Returns whether y was
        shortened."""
        if not self.el.material.positive_J:
            return False
        t, xa, ya = self._trial.array, x.array_r, y.array_r
        ub = self.ub.array_r[self.nw:]
        alpha = 1.0
        for _ in range(11):
            t[:] = xa - alpha * ya
            t[self.nw:] = np.clip(t[self.nw:], 0.0, ub)
            self._unpack(self._trial)
            if self.el.min_jacobian() > 0.0:
                break
            alpha *= 0.5
        else:
            return False       # no admissible halving: the residual there fails the step
        if alpha < 1.0:
            y.scale(alpha)
            return True
        return False

    # ---------------------------------------------------------------- solving
    def solve(self):
        """Newton from pf's current state at the elastic solver's current load; returns the
        iterations when it converged to an admissible state, else None (state restored)."""
        pf, el = self.pf, self.el
        t0 = time.perf_counter()
        saved_w, saved_z, saved_zu = el.w.x.array.copy(), pf.z.x.array.copy(), pf.z_u.x.array.copy()
        self.stats["attempts"] += 1
        self._pack()
        self.ub.array[self.nw:] = pf.ub.array[: self.nz]
        self.x.array[self.nw:] = np.clip(self.x.array[self.nw:], 0.0, self.ub.array[self.nw:])
        self.snes.setTolerances(rtol=self.rtol, atol=1e-10 * max(el._r0 or 1.0, 1.0), stol=0.0,
                                max_it=self.max_iterations)
        self.snes.setVariableBounds(self.lb, self.ub)
        with np.errstate(all="ignore"):
            self.snes.solve(None, self.x)
        reason, its = self.snes.getConvergedReason(), self.snes.getIterationNumber()
        self._unpack(self.x)
        # admissible where it ended (the line search's last trial need not be the iterate)
        self._min_J = el.min_jacobian() if el.material.positive_J else np.inf
        ok = (reason > 0 and self._min_J > 0
              and np.all(np.isfinite(self.x.array_r)))
        if ok:
            el.accept(el.current_load)   # the next u solve starts from this u, not the pass's
            self.stats["converged"] += 1
            self.stats["iterations"] += its
        else:
            el.w.x.array[:] = saved_w
            el.w.x.scatter_forward()
            pf.z.x.array[:] = saved_z
            pf.z.x.scatter_forward()
            pf.z_u.x.array[:] = saved_zu    # the z the saved u is in equilibrium with
        self.time += time.perf_counter() - t0
        self.last = {"reason": int(reason), "iterations": int(its), "min_J": float(self._min_J)}
        return its if ok else None

    def destroy(self):
        for obj in (self.snes, self.A, self.b, self.x, self.lb, self.ub, self._trial):
            obj.destroy()

