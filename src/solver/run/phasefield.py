"""One phase-field case of the confined layer end to end (`solver phasefield`): graded mesh
along both growth paths of a pre-crack (or, without pre-crack, the poker-chip set-up, along
the `geometry.refine` segments where cracks may nucleate), staggered solve over λ, history
table, sidecar, fields and pictures, written atomically; checkpointed after every step.

Output directory:
  history.csv      per λ: force on the layer (N/mm; N for the axisymmetric disc), elastic and
                   dissipated energy of the meshed model (N; N·mm per radian), broken-zone extents
                   along x and y from the crossing point and arm growth (mm), leading arm,
                   min z and where it is (mm), the longest edge in the broken zone (mm),
                   staggered passes, cut-backs, wall time
  phasefield.json  the sidecar (solver.run.driver) with the nucleation constants (δ^ε, β₁, β₂,
                   W_ts, W_hs), the actual element size on the paths, the first growth
  fields.xdmf      z and u at the last λ (output.fields)
  snapshot.npz     z and u at the nodes (serial runs): what the figures' contour panels draw
  z.png            z on the reference and on the deformed configuration (serial runs)
  mesh.msh         the mesh of the run (the last one, when the run was refined)

A crack that leaves the mesh that resolves ε is handled by the rules of `run.resolution`; a
crack that runs at fixed load, under `solver.damage_control`, by those of `run.pathcontrol`.
"""

import math
import shutil
import time

import numpy as np
from mpi4py import MPI

from ..cases import jcurve as jcurve_case
from ..cases.phasefield import crack_segments, layer_geometry, resolve_phasefield
from ..errors import InputError, PassLimit, Unstable
from ..fem import compat as C
from ..fem.meshmetrics import distance_to_segments, longest_edges
from ..fem.phasefield import PhaseFieldSolver
from ..io.checkpoint import Checkpoint
from ..layer.cracks import FORCE_FACTOR
from ..physics.fracture import PhaseFieldModel
from ..physics.nucleation import make_nucleation, patch_factors
from ..plots.zfield import picture
from .driver import Run, Stop, execute
from .driver import record_invalid as _record_invalid
from .pathcontrol import DamageControlRules
from .resolution import ResolutionRules

COLUMNS = ["stretch", "force", "elastic_energy", "dissipated_energy", "extent_x", "extent_y",
           "growth_H", "growth_V", "leading_arm", "min_z", "min_z_x", "min_z_y", "h_broken", "passes",
           "cutbacks", "wall_time"]


def path_element_size(domain, geom):
    """Largest edge (mm) among cells with a vertex within 2h of a refine path: the h that δ^ε
    must use (the mesh actually there, not the nominal size)."""
    msh = domain.mesh
    x = msh.geometry.x[:, :2]
    dm = C.geometry_dofmap(msh)[: msh.topology.index_map(2).size_local, :3]
    near = distance_to_segments(x, geom.refine_paths) < 2.0 * geom.refine_paths[0][4]
    h = longest_edges(x, dm[near[dm].any(axis=1)])
    return msh.comm.allreduce(float(h.max(initial=0.0)), op=MPI.MAX)


def arm_growth(a, extent_x, extent_y):
    """(growth of the H arm, growth of the V arm, leading arm "H" | "V" | "both" | "none"), mm:
    how far the broken zone reaches beyond the pre-crack tips (arm lengths a = (a_H, a_V), mm;
    0 without pre-crack, where it is the extent of a nucleated crack)."""
    a_h, a_v = a
    gh = max(0.0, extent_x - a_h) if extent_x > 0 else 0.0
    gv = max(0.0, extent_y - a_v) if extent_y > 0 else 0.0
    lead = "none" if max(gh, gv) == 0 else ("H" if gh > gv else "V" if gv > gh else "both")
    return gh, gv, lead


def force_peak(rows):
    """The largest force of the table: {"stretch", "force", "passed"} (passed: a later row
    carries less), None without rows."""
    if not rows:
        return None
    i = max(range(len(rows)), key=lambda k: rows[k]["force"])
    return {"stretch": rows[i]["stretch"], "force": rows[i]["force"], "passed": i < len(rows) - 1}


class PhaseFieldRun(DamageControlRules, ResolutionRules, Run):
    kind, table, sidecar_name = "phasefield", "history.csv", "phasefield.json"

    def prepare(self, out_dir):
        self.columns, self.out_dir = COLUMNS, out_dir
        self.ckpt = Checkpoint(out_dir, self.cfg, self.comm)
        self.resumed = self.ckpt.load()
        # stays when a refinement starts the solver again (which clears self.resumed)
        self.resumed_from = None if self.resumed is None else 1.0 + self.resumed[1]
        if self.comm.rank == 0 and self.resumed is None:
            self.ckpt.mesh_path.unlink(missing_ok=True)    # a mesh of other parameters
        self.comm.barrier()
        self.restore_state(self.ckpt.meta)     # a refined mesh's paths, when resumed on it

    def mesh_target(self, work):
        return self.ckpt.mesh_path       # kept with the checkpoint, so a resumed run reuses it

    def setup(self, domain):
        cfg, fr, sc, geom = self.cfg, self.cfg["fracture"], self.cfg["solver"], self.geometry
        self.domain = domain
        self.h = h = path_element_size(domain, geom)
        if h > fr["eps"] / 2.0:
            raise InputError("fracture.eps", fr["eps"], f"the mesh on the crack paths has h = {h:.3g} mm, "
                             f"which does not resolve ε (need h <= ε/2; refine or raise ε)")
        # δ^ε is calibrated for the first mesh's h and kept on the meshes refined after it:
        # the model must not change within a run (the rows kept from the old mesh are its)
        self.h_model = self.h_model or h
        nuc = make_nucleation(self.material, fr, self.h_model)
        if fr["sigma_hs_scatter"] is not None:
            scat = fr["sigma_hs_scatter"]
            V0 = C.functionspace(domain.mesh, "DG", 0)
            n0 = V0.dofmap.index_map.size_local
            nuc = nuc.scattered(V0, patch_factors(V0.tabulate_dof_coordinates()[:n0], scat["patch"],
                                                  scat["amplitude"], scat["seed"]))
        self.nuc = nuc
        model = PhaseFieldModel(self.material, nuc, eta=fr["eta"], eta_kappa=fr["eta_kappa"],
                                volumetric=fr["volumetric"])
        axisymmetric = cfg["kinematics"] == "axisymmetric"
        # reaction of the model → force on the whole layer: mirror about x = 0 per unit depth
        # (N/mm), or the whole disc (N) when axisymmetric (reaction per radian × 2π)
        self.factor, self.force_unit = (2.0 * math.pi, "N") if axisymmetric else (FORCE_FACTOR, "N/mm")
        origin = None if cfg["geometry"]["crack"] == "none" else geom.config.crossing(geom)
        self.pf = pf = PhaseFieldSolver(
            domain, model, geom.conditions(), z_intact=[n for n in ("top", "bottom") if n in domain.names],
            formulation=cfg["formulation"], origin=origin, irreversibility=fr["irreversibility"],
            tol_z=sc["tol_z"], max_passes=sc["max_passes"], acceleration=sc["acceleration"],
            switch=sc["switch"], hold_broken=sc["hold_broken"], max_iterations=sc["max_newton"],
            monolithic_after=sc["monolithic_after"], linesearch=sc["linesearch"],
            predictor=sc["predictor"], reuse_jacobian=sc["reuse_jacobian"],
            u_rtol_passes=sc["u_rtol_passes"], pass_newton=sc["pass_newton"], axisymmetric=axisymmetric,
            damage_control_after=None if sc["damage_control"] is None else sc["damage_control_after"])
        if sc["time_limit"] is not None:
            pf.deadline = time.perf_counter() + sc["time_limit"]
        pf.max_total_passes = sc["max_total_passes"]
        if cfg["stop"]["arm_growth"] is not None:
            pf.on_pass = self._stop_if_running
        if self.resumed is not None:
            self.rows, load, parts = self.resumed
            arrays = self.take_up(parts)
            self.resumed = (self.rows, load, arrays)
            self._saved_damage = (arrays.pop("damaged_at", None), self._saved_damage[1])
            self._saved_path = {k: arrays.pop(k) for k in ("path_w", "path_z") if k in arrays}
            pf.restore(load, **arrays)
        a = 0.0 if cfg["geometry"]["crack"] == "none" else cfg["geometry"]["a"]
        self.crack_a = (a, a)
        if cfg["geometry"]["crack"] != "none":   # arm growth is of the damage attached to it
            pf.precrack = ([seg[:4] for seg in crack_segments(cfg)], 2.0 * h)
        if cfg["geometry"]["precrack"] != "geometric":
            # growth is measured from the band's own broken extent (its core reaches a + h)
            band = pf.crack_band(crack_segments(cfg))
            if self.resumed is None:
                pf.set_z(band)
            ex0, ey0 = pf.broken_extent(z=band)
            g0 = cfg["geometry"]["crack"]
            self.crack_a = (ex0 if g0 != "vertical" else 0.0, ey0 if g0 != "horizontal" else 0.0)

    def take_up(self, parts):
        """This rank's arrays of a checkpoint's `parts` (all ranks agree on whether they can);
        InputError naming --out if they are not of this run's mesh."""
        try:
            arrays, why = self.pf.localize(parts), None
        except (KeyError, ValueError) as err:
            arrays, why = None, str(err).strip("'\"")
        why = self.comm.allgather(why)
        if any(why):
            raise InputError("--out", str(self.out_dir), (
                f"its checkpoint {self.ckpt.dir} does not fit this run's mesh "
                f"({next(w for w in why if w)}; {self.ckpt.describe_writer()}); move the "
                f"checkpoint away to start from λ = 1"))
        return arrays

    def _record(self, t, st, progress):
        pf = self.pf
        ex, ey = pf.broken_extent()
        gh, gv, lead = arm_growth(self.crack_a, ex, ey)
        e = pf.energies()
        h_broken, hx, hy = pf.broken_cell_size()
        row = {"stretch": 1.0 + t, "force": self.factor * pf.elastic.reaction("top", 1),
               "elastic_energy": e["elastic"], "dissipated_energy": e["dissipated"],
               "extent_x": ex, "extent_y": ey, "growth_H": gh, "growth_V": gv, "leading_arm": lead,
               "min_z": pf.min_z(), **dict(zip(("min_z_x", "min_z_y"), pf.min_z_point())),
               "h_broken": h_broken, "passes": st.newton_iterations, "cutbacks": st.cutbacks,
               "wall_time": st.wall_time}
        self.rows.append(row)
        if progress:
            progress(f"λ = {row['stretch']:.4f}  force = {row['force']:.4g} {self.force_unit}  growth H/V = "
                     f"{gh:.3g}/{gv:.3g} mm  min z = {row['min_z']:.3f}  passes {st.newton_iterations}"
                     f"  {st.wall_time:.1f} s")
        state = pf.state()
        self._track_damage(state=state)
        self._checkpoint(t, state)
        self._stop_if_unresolved(row, (h_broken, hx, hy))
        self._stop_if_nucleated(row)
        self._stop_if_grown(row)
        self._stop_if_past_peak()

    def _stop_if_grown(self, row):
        growth = self.cfg["stop"]["arm_growth"]
        if growth is not None and max(row["growth_H"], row["growth_V"]) >= growth:
            raise Stop("ok", f"an arm grew by {growth:g} mm{self._refined()}")

    def _stop_if_past_peak(self):
        """End the run once the force has fallen by the fraction stop.force_drop below the
        largest force so far: a force peak is passed (the first one; stated in the reason)."""
        drop = self.cfg["stop"]["force_drop"]
        if drop is None or not self.rows:
            return
        peak, last = force_peak(self.rows), self.rows[-1]
        if peak["force"] > 0 and last["force"] <= (1.0 - drop) * peak["force"]:
            raise Stop("ok", f"a force peak is passed: {peak['force']:.5g} {self.force_unit} at λ = "
                       f"{peak['stretch']:.5g}, and at λ = {last['stretch']:.5g} the force is "
                       f"{last['force']:.5g} {self.force_unit}, {1.0 - last['force'] / peak['force']:.1%} "
                       f"below it (stop.force_drop {drop:g}){self._refined()}")

    def growth(self, extent):
        return arm_growth(self.crack_a, *extent)

    def _ramp(self, progress):
        pf = self.pf
        if progress and self.resumed is not None:
            progress(f"resuming from the checkpoint at λ = {1.0 + self.resumed[1]:.4f} "
                     f"({len(self.rows)} steps done)")
        if self.rows:
            if self._damaged_at is None:
                self._resume_damage()     # resumed: the checkpoint's record of the damage so far
            self._stop_if_grown(self.rows[-1])
            self._stop_if_past_peak()
        if self.path_since is not None:     # resumed under damage control
            return self._follow_path(progress)
        todo = [lam - 1.0 for lam in jcurve_case.stretches(self.cfg) if lam - 1.0 > pf.current_load + 1e-12]
        try:
            pf.ramp(todo, lambda t, st: self._record(t, st, progress),
                    max_cutbacks=self.cfg["solver"]["max_cutbacks"])
        except Unstable as err:
            self._switch_to_damage_control(err, progress)

    def limit_reason(self, err):
        if isinstance(err, PassLimit):
            return (f"budget of {self.cfg['solver']['max_total_passes']} staggered passes "
                    f"(solver.max_total_passes) used up after λ = {1.0 + self.pf.current_load:.5g}")
        return (f"wall-time limit of {self.cfg['solver']['time_limit']:g} s (solver.time_limit) reached "
                f"after λ = {1.0 + self.pf.current_load:.5g}")

    def failure_reason(self, err):
        why, self.failed_step = err.reason, None
        if self.pf.failed_extent is not None:
            gh, gv, lead = arm_growth(self.crack_a, *self.pf.failed_extent)
            self.failed_step = {"stretch": 1.0 + self.pf.current_load, "growth_H": gh, "growth_V": gv,
                                "running_arm": lead}
            if lead != "none":
                why += (f"; in the (unconverged) passes of the failed step the {lead} arm ran by "
                        f"{max(gh, gv):.3g} mm")
        return why + self._refined()

    def write_fields(self, work):
        pf = self.pf
        if self.cfg["output"]["fields"]:
            u = pf.elastic.displacement()
            u.name = "u"
            C.write_function_xdmf(work / "fields.xdmf", self.domain.mesh, [pf.z, u])
        if self.comm.size == 1:   # the figures' contour panels draw this (serial runs only)
            snap = pf.snapshot()
            np.savez_compressed(work / "snapshot.npz", **snap)
            if self.cfg["output"]["picture"]:
                picture(snap, work / "z.png", self.rows[-1]["stretch"] if self.rows else 1.0)
        if self.comm.rank == 0:
            shutil.copy(self.mesh_path, work / "mesh.msh")

    def describe(self):
        pf = self.pf
        running = self.running_step
        return {"resumed_from": self.resumed_from,
                "first_growth": next(({"stretch": r["stretch"], "arm": r["leading_arm"]}
                                      for r in self.rows if r["leading_arm"] != "none"),
                                     running and running.get("running_arm") and
                                     {"stretch": running["stretch"], "arm": running["running_arm"]}),
                "running_step": running, "nucleated_elsewhere": self.nucleated,
                "damage_control": self.path_since,
                "force_peak": force_peak(self.rows),
                "failed_step": getattr(self, "failed_step", None), "kinematics": self.cfg["kinematics"],
                "force_unit": self.force_unit, "nucleation": self.nuc.describe(), "h_paths": self.h,
                "stats": {**pf.stats, **pf.elastic.stats, **({"monolithic": dict(pf.monolithic.stats)} if pf.monolithic else {})},
                "timings": {**pf.timings, **({"monolithic": pf.monolithic.time} if pf.monolithic else {})},
                "irreversibility": self.cfg["fracture"]["irreversibility"],
                "refinement": {"added_paths": [list(p) for p in self.added], "meshes": list(self.refinements)}}

    def destroy(self):
        self.pf.destroy()

    def finish(self):
        self.ckpt.remove()


def run_phasefield(given, out_dir, mesh_path=None, progress=print, comm=MPI.COMM_WORLD):
    """Run the phase-field case `given` (partial mapping) into `out_dir`; returns the sidecar."""
    cfg = resolve_phasefield(given)
    run = PhaseFieldRun(cfg, layer_geometry(cfg), jcurve_case.material(cfg), comm)
    return execute(run, out_dir, mesh_path, progress)


def record_invalid(case, out_dir, reason):
    """Write the result of a phase-field case that could not run (status "invalid")."""
    _record_invalid(PhaseFieldRun, COLUMNS, case, out_dir, reason)
