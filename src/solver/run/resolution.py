"""What a phase-field run does when its crack leaves the mesh that resolves ε (the broken zone,
or damage below solver.refine_below, reaches a cell longer than ε/2: an unstable run past the
refined path, a crack nucleated elsewhere, a diffuse damage zone in coarse cells) or the
pre-crack, so that no result is the coarse mesh's:

* refined where the crack went: the case goes on on a mesh that also has h = (h/ε)·ε over
  the cells longer than ε/2 where z < REFINE_BELOW (or solver.refine_below, if higher) and
  a margin around them
  (`solver.layer.refinement`), up to `solver.refine_passes` times. It goes on from the last
  tabled step at which the old mesh's coarse cells (longer than ε/2) that the added paths
  refine (their design size at most FINER times the old one) were still intact (z ≥ INTACT
  at their vertices): that state is carried over to the new mesh (`fem.transfer`) and the
  rows up to it are kept. Until then
  the two meshes differed only where the material was elastic, so going on from there
  differs from solving again from λ = 1 on the new mesh only by the old mesh's
  discretisation error of the elastic field. The states such a choice can need, the step
  before each step that damaged a coarse vertex for the first time, are kept with the
  checkpoint (at most MAX_KEPT, thinned evenly), and each checkpoint holds the step at which
  every coarse vertex was first damaged, so that a resumed run chooses as the run would have
  without the interruption. A state that does not fit the new mesh (the carried displacement
  inverts an unbroken element) is passed over for the kept step before it. Without such a
  step (damage there from the first step on; or a checkpoint without that record: its damage
  then counts as begun at the start), or if none fits, the case is solved again from λ = 1. The
  sidecar's `refinement` lists every mesh given up on and the λ the next one went on from;
  after `solver.refine_passes` meshes, `unresolved`.
  The refined meshes are built from the case's geometry (a mesh given by --mesh is used until
  the first refinement) and kept with the checkpoint, so that a resumed run goes on on its mesh.
* a running crack ends a run that waits for an arm growth: an arm that has run by
  `stop.arm_growth` on the resolved mesh in the passes of a step, and then cannot finish the
  step there (it runs on into coarse cells or is still running after `solver.max_passes`),
  ends the run `ok` at that λ, the step's growth in the sidecar's `running_step`.
* a crack nucleated away from the pre-crack (broken points apart from the zone attached to
  it, `PhaseFieldSolver.broken_parts`) is noted in the sidecar's `nucleated_elsewhere` and
  ends a run that waits for an arm growth: which arm grows is then no longer the question.

`ResolutionRules` is a mixin of `PhaseFieldRun`: it uses the run's `cfg`, `rows`, `geometry`,
`pf` (the PhaseFieldSolver), `ckpt` (its Checkpoint), `mesh_path`, `mesh_stats`, `load_mesh`,
`setup`, `growth(extent)` → (growth H, growth V, leading arm) and `_ramp(progress)`.
"""

import dataclasses

import numpy as np
from mpi4py import MPI

from ..errors import InputError
from ..layer.refinement import cell_points, damage_paths, design_sizes, path_sizes
from ..physics.fracture import BROKEN
from ..plots.common import fixed
from .driver import Stop

#: the points refined on the next mesh: damaged well past the diffuse zone ahead of a crack
#: (z = 0.5 lies about 0.6ε from the crack line of the optimal AT1 profile)
REFINE_BELOW = 0.5
#: a vertex with z at or above this is intact: AT1 keeps z = 1 until the driving force passes
#: its threshold, so z just below 1 is damage that has begun
INTACT = 0.999
#: the most states kept for a refined mesh to go on from (about 2.5 MB each for the Kamarei disc)
MAX_KEPT = 48
#: a point that the new mesh is built at most this fraction of the old size for is refined by
#: it: finer than the scatter of a triangulation's own cells about its design size (0.8-1.4)
FINER = 0.8


class ResolutionRules:
    added = ()           # refine paths added where damage went ((x0, y0, x1, y1, h), ...)
    refinements = ()     # the meshes given up on: {"last_stretch", "reason", "n_cells", "added"}
    running_step = None  # the step stopped in its passes with its arm running (_stop_if_running)
    _reached = None      # what the passes of the step so far have shown (_stop_if_running)
    nucleated = None     # the first crack seen away from the pre-crack: {"stretch", "x", "y", ...}
    _damaged_at = None   # per z dof of a coarse vertex: rows when z < INTACT first (-1: not yet)
    _coarse = None       # mask of the coarse vertices (of cells longer than ε/2) among the z dofs
    _kept = None         # {rows: (load, state)}: the steps a refined mesh may go on from
    _last = None         # (rows, load, state) of the last tabled step
    _saved_damage = (None, {})   # what a resumed checkpoint held: (_damaged_at, {rows: load} kept)
    h_model = None       # the h (mm) δ^ε is calibrated for: the first mesh's, on every mesh of the run

    def restore_state(self, meta):
        """Take up what a checkpoint's `meta` saved (resume_state): the refinement, the crack
        nucleated away from the pre-crack, the kept states (the first damage of the coarse
        vertices comes with the loaded arrays, once the solver can take them up)."""
        self._saved_damage = (None, meta.get("kept", {}))   # the damage: taken up in setup
        self.refinements = list(meta.get("refinements", []))
        self.added = tuple(map(tuple, meta.get("added", [])))
        self.geometry = dataclasses.replace(self.geometry,
                                            refine_paths=self.geometry.refine_paths + self.added)
        self.nucleated = meta.get("nucleated")
        self.h_model = meta.get("h_model")

    def mesh_source(self, given, work):
        # resumed on a refined mesh: that one (kept with the checkpoint), not --mesh
        return (self.ckpt.mesh_path, True) if self.added else super().mesh_source(given, work)

    def resume_state(self):
        return {"added": [list(p) for p in self.added], "refinements": self.refinements,
                "nucleated": self.nucleated, "h_model": self.h_model,
                "kept": {str(k): v[0] for k, v in (self._kept or {}).items()}}

    def _checkpoint(self, load, state):
        """Save the tabled step (`state`: the solver's `state()`) with what these rules need
        to go on alike after a resume: the kept states it relies on, the coarse vertices' first
        damage."""
        extra = {} if self._damaged_at is None else {"damaged_at": self._damaged_at}
        self.ckpt.save(self.rows, load, meta=self.resume_state(), keep=sorted(self._kept or ()),
                       **state, **extra)

    def _resume_damage(self):
        """On resuming: the coarse vertices' first damage and the kept states as the
        checkpoint saved them; without them, its damage counts as begun at the start.
        Collective."""
        damaged_at, kept = self._saved_damage
        states = {}
        for k, load in kept.items():
            parts = self.ckpt.load_kept(int(k))
            states[int(k)] = (load, None if parts is None else self.take_up(parts))
        if damaged_at is None or any(s is None for _, s in states.values()):
            return self._track_damage(resumed=True)
        self._coarse = self.pf.coarse_vertices(self.cfg["fracture"]["eps"] / 2.0)
        self._damaged_at, self._kept = damaged_at, states
        self._last = (len(self.rows), self.pf.current_load, self.resumed[2])

    def _stop_if_running(self, t, extent, passes, parts):
        """End the run in the passes of a step that has shown what the run waits for on the
        mesh that resolves ε (an arm grown by stop.arm_growth, or a crack nucleated away from
        the pre-crack) and then cannot finish the step there: the damage runs on into cells
        that do not resolve ε, or still runs after solver.max_passes (unstable growth, the
        passes following the crack about one element each). A step that converges is tabled
        and ends the run as before."""
        limit = self.cfg["fracture"]["eps"] / 2.0
        resolved = self.pf.broken_cell_size()[0] <= limit
        key = [1.0 + t, len(self.rows)]          # this attempt at this step
        if self._reached is not None and self._reached["attempt"] != key:
            self._reached = None
        if self._reached is None:
            # on the resolved mesh only: one z update can break the path and the coarse cells
            # beyond at once, and damage on coarse cells is the mesh's
            gh, gv, lead = self.growth(extent if resolved else self.pf.broken_extent(h_max=limit, parts=parts))
            elsewhere = self.pf.broken_elsewhere(h_max=limit, parts=parts)
            if max(gh, gv) >= self.cfg["stop"]["arm_growth"]:
                self._reached = {"what": "arm", "growth_H": gh, "growth_V": gv, "running_arm": lead}
            elif elsewhere is not None:
                self._reached = {"what": "nucleated", **elsewhere}
            if self._reached is not None:
                self._reached.update(attempt=key, stretch=1.0 + t, passes=passes)
        if self._reached is None or (resolved and passes < self.cfg["solver"]["max_passes"]):
            return
        r = self.running_step = {k: v for k, v in self._reached.items() if k != "attempt"}
        how = ("ran on into cells that do not resolve ε" if not resolved
               else f"was still running after {passes} passes")
        if r["what"] == "nucleated":
            self.nucleated = self.nucleated or {k: r[k] for k in ("stretch", "x", "y", "size_x", "size_y")}
            shown = self._nucleated_text(r)
        else:
            shown = (f"an arm grew by {self.cfg['stop']['arm_growth']:g} mm: the {r['running_arm']} arm had "
                     f"run by {max(r['growth_H'], r['growth_V']):.3g} mm")
        raise Stop("ok", f"{shown} at fixed λ = {r['stretch']:.5g} after {r['passes']} staggered passes, "
                         f"and the damage {how} (unstable growth; that step's state is not converged and "
                         f"not in the table){self._refined()}")

    def _stop_if_unresolved(self, row, broken):
        """End the mesh's run (`unresolved`: refined by `run.resolution`) once the broken zone
        (`broken`: its largest cell (h, x, y), mm), or damage below solver.refine_below, has
        reached a cell longer than ε/2: the crack has left the mesh that resolves ε (an unstable
        run past the refined path, a crack nucleated elsewhere, a diffuse zone in coarse cells),
        and what follows would be the mesh's, not ε's."""
        eps, below = self.cfg["fracture"]["eps"], self.cfg["solver"]["refine_below"]
        # damage below refine_below includes the broken zone: its largest cell is the one to check
        what, (h, x, y) = (("the broken zone", broken) if below <= BROKEN else
                           (f"damage (z < {below:g}, solver.refine_below)", self.pf.broken_cell_size(below)))
        if h > eps / 2.0:
            raise Stop("unresolved", f"at λ = {row['stretch']:.5g} {what} reached a cell of h = "
                       f"{h:.3g} mm at (x, y) = ({fixed(x, 3)}, {fixed(y, 3)}) mm, which does not "
                       f"resolve ε = {eps:g} mm (h <= ε/2 needed); the rows up to here "
                       f"are kept; refine there (geometry.refine, geometry.path_length)")

    def _nucleated_text(self, e):
        return (f"a crack nucleated away from the pre-crack, at (x, y) = ({fixed(e['x'], 3)}, {fixed(e['y'], 3)}) mm "
                f"(broken over {fixed(e['size_x'], 3)} × {fixed(e['size_y'], 3)} mm), before either arm grew by "
                f"{self.cfg['stop']['arm_growth']:g} mm")

    def _stop_if_nucleated(self, row):
        """After a converged step: note a crack nucleated away from the pre-crack, and end a run
        that waits for an arm growth (which arm grows is then no longer the question)."""
        e = self.pf.broken_elsewhere()
        if e is None:
            return
        self.nucleated = self.nucleated or {"stretch": row["stretch"], **e}
        if self.cfg["stop"]["arm_growth"] is not None:
            raise Stop("ok", f"{self._nucleated_text(e)}, at λ = {row['stretch']:.5g}{self._refined()}")

    def solve(self, progress):
        while True:
            try:
                return self._ramp(progress)
            except Stop as stop:
                if stop.status != "unresolved":
                    raise
                if len(self.refinements) >= self.cfg["solver"]["refine_passes"]:
                    raise Stop(stop.status, stop.reason + self._refined()) from None
                self._refine_where_damaged(stop, progress)

    def _track_damage(self, resumed=False, state=None):
        """After a tabled step (or on resuming, `resumed`): note the coarse vertices where
        damage has begun (z < INTACT) for the first time, and keep the state of the step before
        (what a mesh refined there can go on from). On resuming, the damage of the checkpoint's
        state counts as begun at the start. `state`: the solver's `state()` if already taken."""
        pf, n = self.pf, len(self.rows)
        if self._damaged_at is None:
            self._coarse = pf.coarse_vertices(self.cfg["fracture"]["eps"] / 2.0)
            self._damaged_at = np.full(len(self._coarse), -1)
            self._kept = {}
        new = self._coarse & (pf.z.x.array < INTACT) & (self._damaged_at < 0)
        self._damaged_at[new] = 0 if resumed else n
        needed = len(self.refinements) < self.cfg["solver"]["refine_passes"]   # a mesh to go on to
        if needed and self.comm.allreduce(int(new.any()), op=MPI.MAX) and self._last is not None:
            self._kept[self._last[0]] = self._last[1:]
            self.ckpt.save_kept(self._last[0], **self._last[2])
            if len(self._kept) > MAX_KEPT:      # thin out evenly, keeping the first and the last
                for k in sorted(self._kept)[1:-1:2]:
                    del self._kept[k]
        self._last = (n, pf.current_load, pf.state() if state is None else state)

    def _go_on_from(self, old_points, old_sizes, damaged_at, paths):
        """[(rows, load, state), ...]: the kept steps at which the coarse vertices at
        `old_points` (n, 2) of the old mesh (built for `old_sizes` there), damaged first at
        `damaged_at` rows (-1: not yet), were intact wherever the added `paths` make the new
        mesh finer (FINER), latest first; empty if there is none after λ = 1. Collective.
        The design sizes decide, not the new mesh's cells: elsewhere the two triangulations
        differ only by their scatter about the same sizes."""
        refined = (path_sizes(self.geometry, paths, old_points) <= FINER * old_sizes) & (damaged_at >= 0)
        first = self.comm.allreduce(int(damaged_at[refined].min(initial=2 ** 62)), op=MPI.MIN)
        steps = {**self._kept, self._last[0]: self._last[1:]} if self._last else {}
        return [(k, *steps[k]) for k in sorted(steps, reverse=True) if 0 < k < first]

    def _refine_where_damaged(self, stop, progress):
        """Go on on a mesh that also resolves ε in the cells longer than ε/2 where z <
        REFINE_BELOW now: from the state of the last step whose damage the old mesh resolved
        (`_go_on_from`), else from λ = 1."""
        pf, geom = self.pf, self.geometry
        h = geom.refine_paths[0][4]
        plateau = geom.plateau(h)
        # only where the old mesh does not resolve ε: re-refining the fringe of a resolved
        # crack's diffuse zone would make the new mesh differ there from the step it went on
        # from, and push that step back to where the fringe began to damage
        below = max(REFINE_BELOW, self.cfg["solver"]["refine_below"])
        mine = cell_points(pf.damaged_cells(below, longer_than=self.cfg["fracture"]["eps"] / 2.0), plateau / 4.0)
        damaged = np.concatenate(self.comm.allgather(mine))
        try:
            paths = damage_paths(damaged, h, plateau, geom.bounds())
            dataclasses.replace(geom, refine_paths=geom.refine_paths + paths).validate()
        except (ValueError, InputError) as err:
            raise Stop("unresolved", f"{stop.reason}; not refined: {err}") from None
        record = {"last_stretch": self.rows[-1]["stretch"], "reason": stop.reason,
                  "n_cells": self.mesh_stats["n_cells"], "added": len(paths), "went_on_from": 1.0}
        self.refinements.append(record)
        used, rows = pf.passes_used, self.rows
        old_points, damaged_at = pf.coords[self._coarse], self._damaged_at[self._coarse]
        self.added += paths
        self.resumed = self._reached = None
        self.ckpt.discard_steps()
        if self.comm.rank == 0:
            self.ckpt.mesh_path.unlink(missing_ok=True)      # this run's own mesh, replaced
        self.restart(dataclasses.replace(geom, refine_paths=geom.refine_paths + paths), self.ckpt.mesh_path)
        self.pf.passes_used = used           # solver.max_total_passes bounds every mesh's passes
        starts = self._go_on_from(old_points, design_sizes(geom, old_points), damaged_at, paths)
        self._damaged_at = self._last = self._kept = None       # of the old mesh
        # the latest step whose state fits the new mesh: at a strained pre-crack tip, which
        # both meshes resolve but triangulate apart, a late state can invert an element
        for n, load, state in starts:
            if self.pf.carry_from(pf.carried_fields(state), load, used):
                self.rows, record["went_on_from"] = rows[:n], 1.0 + load
                self._track_damage(resumed=True)
                self._checkpoint(load, self._last[2])
                break
        if self.nucleated is not None and self.nucleated["stretch"] > record["went_on_from"]:
            self.nucleated = None            # seen after the step the new mesh goes on from
        if progress:
            progress(f"the damage left the mesh that resolves ε at λ = {record['last_stretch']:.4f}; going "
                     f"on from λ = {record['went_on_from']:.4f} on a mesh refined where it went "
                     f"({len(paths)} paths{', the state carried over' if self.rows else ''})")

    def ok_reason(self):
        return super().ok_reason() + self._refined()

    def _refined(self):
        if not self.refinements:
            return ""
        left = "; ".join(f"{r['n_cells']} cells at λ = {r['last_stretch']:.4f}, the next mesh going on "
                         f"from λ = {r.get('went_on_from', 1.0):.4f}" for r in self.refinements)
        return f" (refined where the crack went; it left the coarser meshes: {left})"
