"""What a phase-field run does when its crack leaves the mesh that resolves ε (the broken zone
reaches a cell longer than ε/2: an unstable run past the refined path, or a crack nucleated
elsewhere), so that no result is the coarse mesh's:

* refined where the crack went: the case is solved again from λ = 1 on a mesh that also has
  h = (h/ε)·ε over the cells where z < REFINE_BELOW and a margin around them
  (`solver.layer.refinement`), up to `solver.refine_passes` times; the table is that of the
  last mesh, the sidecar's `refinement` lists every mesh given up on. Then `unresolved`.
* a running crack ends a run that waits for an arm growth: an arm that has run by
  `stop.arm_growth` on the resolved mesh in the passes of a step, and then cannot finish the
  step there (it runs on into coarse cells or is still running after `solver.max_passes`),
  ends the run `ok` at that λ, the step's growth in the sidecar's `running_step`.

`ResolutionRules` is a mixin of `PhaseFieldRun`: it uses the run's `cfg`, `rows`, `geometry`,
`pf` (the PhaseFieldSolver), `ckpt` (its Checkpoint), `mesh_path`, `mesh_stats`, `load_mesh`,
`setup`, `growth(extent)` → (growth H, growth V, leading arm) and `_ramp(progress)`.
"""

import dataclasses

import numpy as np

from ..errors import InputError
from ..layer.refinement import cell_points, damage_paths
from .driver import Stop

#: the points refined on the next mesh: damaged well past the diffuse zone ahead of a crack
#: (z = 0.5 lies about 0.6ε from the crack line of the optimal AT1 profile)
REFINE_BELOW = 0.5


class ResolutionRules:
    added = ()           # refine paths added where damage went ((x0, y0, x1, y1, h), ...)
    refinements = ()     # the meshes given up on: {"last_stretch", "reason", "n_cells", "added"}
    running_step = None  # the step stopped in its passes with its arm running (_stop_if_running)
    _reached = None      # where the arm reached stop.arm_growth in the passes of the step so far

    def restore_refinement(self, meta):
        """Take up the refinement saved in a checkpoint's `meta` (refinement_state)."""
        self.refinements = list(meta.get("refinements", []))
        self._add_paths(tuple(map(tuple, meta.get("added", []))))

    def refinement_state(self):
        return {"added": [list(p) for p in self.added], "refinements": self.refinements}

    def _add_paths(self, paths):
        self.added = tuple(self.added) + tuple(paths)
        self.geometry = dataclasses.replace(self.geometry, refine_paths=self.geometry.refine_paths + tuple(paths))

    def _stop_if_running(self, t, extent, passes):
        """End the run in the passes of a step whose arm has run by stop.arm_growth on the mesh
        that resolves ε and then cannot finish the step there: it runs on into cells that do not
        resolve ε, or is still running after solver.max_passes (unstable growth, the passes
        following the crack about one element each). What the run waits for is known then; a
        step that converges is tabled and stops the run as before."""
        growth = self.cfg["stop"]["arm_growth"]
        gh, gv, lead = self.growth(extent)
        resolved = self.pf.broken_cell_size()[0] <= self.cfg["fracture"]["eps"] / 2.0
        key = [1.0 + t, len(self.rows)]          # this attempt at this step
        if self._reached is not None and self._reached["attempt"] != key:
            self._reached = None
        if self._reached is None and resolved and max(gh, gv) >= growth:
            self._reached = {"attempt": key, "stretch": 1.0 + t, "growth_H": gh, "growth_V": gv,
                             "running_arm": lead, "passes": passes}
        if self._reached is None or (resolved and passes < self.cfg["solver"]["max_passes"]):
            return
        r = self.running_step = {k: v for k, v in self._reached.items() if k != "attempt"}
        how = "ran on into cells that do not resolve ε" if not resolved else f"was still running after {passes}"
        raise Stop("ok", f"an arm grew by {growth:g} mm: the {r['running_arm']} arm had run by "
                         f"{max(r['growth_H'], r['growth_V']):.3g} mm at fixed λ = {r['stretch']:.5g} after "
                         f"{r['passes']} staggered passes and {how}{' passes' * resolved} (unstable "
                         f"growth; that step's state is not converged and not in the table){self._refined()}")

    def solve(self, progress):
        while True:
            try:
                return self._ramp(progress)
            except Stop as stop:
                if stop.status != "unresolved":
                    raise
                if (len(self.refinements) >= self.cfg["solver"]["refine_passes"]
                        or self.mesh_path != self.ckpt.mesh_path):     # a --mesh given is the user's
                    raise Stop(stop.status, stop.reason + self._refined()) from None
                self._refine_where_damaged(stop, progress)

    def _refine_where_damaged(self, stop, progress):
        """Start again from λ = 1 on a mesh that also resolves ε where z < REFINE_BELOW now."""
        pf, geom = self.pf, self.geometry
        h = geom.refine_paths[0][4]
        plateau = geom.r_plateau * h / geom.h_tip
        damaged = np.concatenate(self.comm.allgather(cell_points(pf.damaged_cells(REFINE_BELOW), plateau / 4.0)))
        try:
            paths = damage_paths(damaged, h, plateau, geom.bounds())
            dataclasses.replace(geom, refine_paths=geom.refine_paths + paths).validate()
        except (ValueError, InputError) as err:
            raise Stop("unresolved", f"{stop.reason}; not refined: {err}") from None
        self.refinements.append({"last_stretch": self.rows[-1]["stretch"], "reason": stop.reason,
                                 "n_cells": self.mesh_stats["n_cells"], "added": len(paths)})
        if progress:
            progress(f"the crack left the mesh that resolves ε at λ = {self.rows[-1]['stretch']:.4f}; "
                     f"solving again from λ = 1 on a mesh refined where it went ({len(paths)} paths)")
        pf.destroy()
        self._add_paths(paths)
        self.rows, self.resumed = [], None
        self.ckpt.discard_steps()
        if self.comm.rank == 0:
            self.ckpt.mesh_path.unlink(missing_ok=True)      # this run's own mesh, replaced
        self.setup(self.load_mesh(self.geometry, self.ckpt.mesh_path, build=True))

    def ok_reason(self):
        return super().ok_reason() + self._refined()

    def _refined(self):
        if not self.refinements:
            return ""
        left = ", ".join(f"{r['n_cells']} cells at λ = {r['last_stretch']:.4f}" for r in self.refinements)
        return f" (solved again, refined where the crack went; it left the coarser meshes: {left})"
