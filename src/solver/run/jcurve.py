"""One J-curve case end to end (`solver jcurve`): the layer solved over λ, G at every tip.

Output directory:
  jcurve.csv   stretch, force (N/mm), G_H, G_V (N/mm), spreads, ratio, J/m², min face gap, solver
               statistics per λ (a column that does not apply is left out: no NaN)
  jcurve.json  the sidecar (solver.run.driver) with the tips, units, dofs and timings
  mesh.msh     when the case meshed itself; fields.xdmf (u, p at the last λ) on request
  mesh_tip<k>.msh  the tip meshes of the retries, when the given tip mesh had a limit point

A tip mesh can have a limit point of its own: its tip elements lose stability at a stretch that
the continuum solution passes (the Jacobian nearly singular, `diagnosis.NEAR_SINGULAR`, with
its mode within the h_tip plateau of a tip; docs/findings.md). Then the case is solved again
from λ = 1 on a tip mesh TIP_MESH_FACTOR times finer, up to `solver.tip_mesh_retries` times;
the table is that of the last mesh (one mesh for the whole curve) and the sidecar's `tip_mesh`
lists every attempt.
"""

import dataclasses
import time

from mpi4py import MPI

from ..cases import jcurve as case_keys
from ..layer.cracks import arm_tips
from ..layer.jcurve import LayerJCurve
from ..errors import Limit, SolveError
from .driver import Run, execute

#: h_tip of a retry over that of the mesh before it: G changes by about 0.02 % between the two
#: (first-order convergence, 0.1 % from 0.0025 to 0.00125 mm), while the tip elements differ
TIP_MESH_FACTOR = 0.8

UNITS = {"stretch": "-", "force": "N/mm (per unit depth, full layer)", "G": "N/mm", "G_J_m2": "J/m^2",
         "spread": "(max-min)/|mean| over J domains",
         "min_face_gap": "mm, smallest opening of the crack faces on symmetry lines "
                         "(< 0: faces overlap; no contact is modelled)", "wall_time": "s"}


def columns(h, v, extra_tips, faces):
    """The table's columns for a layer with tips h, v (either may be None: a single crack or
    none) and `extra_tips`; a column that does not apply is left out (no table holds a NaN)."""
    cols = ["stretch", "force"]
    cols += [c for tip, n in ((h, "H"), (v, "V")) if tip for c in (f"G_{n}", f"G_{n}_spread")]
    cols += ["G_ratio"] if h and v else []
    cols += [f"G_{n}_J_m2" for tip, n in ((h, "H"), (v, "V")) if tip]
    cols += ["min_face_gap"] if faces else []
    cols += ["newton_iterations", "cutbacks", "wall_time"]
    return cols + [c for t in extra_tips for c in (f"G_{t.name}", f"G_{t.name}_spread")]


def row_dict(row, h, v, extra_tips):
    """A table row (dict) of a `JCurveRow`."""
    d = {"stretch": row.stretch, "force": row.force, "min_face_gap": row.min_face_gap,
         "newton_iterations": row.newton_iterations, "cutbacks": row.cutbacks,
         "wall_time": row.wall_time}
    for tip, n in ((h, "H"), (v, "V")):
        if tip:
            g = row.G[tip.name]
            d.update({f"G_{n}": g.mean, f"G_{n}_spread": g.spread, f"G_{n}_J_m2": 1000.0 * g.mean})
    if h and v and d["G_V"] != 0:
        d["G_ratio"] = d["G_H"] / d["G_V"]
    for tip in extra_tips:
        d[f"G_{tip.name}"] = row.G[tip.name].mean
        d[f"G_{tip.name}_spread"] = row.G[tip.name].spread
    return d


class JCurveRun(Run):
    kind, table, sidecar_name = "jcurve", "jcurve.csv", "jcurve.json"
    attempts = ()      # the tip meshes given up on: {"h_tip", "last_stretch", "reason"} each

    def setup(self, domain):
        sc = self.cfg["solver"]
        self.domain = domain
        self.case = LayerJCurve(self.geometry, domain, self.material, self.cfg["formulation"],
                                domains=self.cfg["j_domains"], h_tip=self.geometry.h_tip,
                                rtol=sc["rtol"], atol=sc["atol"], max_iterations=sc["max_iterations"],
                                quadrature_degree=sc["quadrature_degree"])
        self.h, self.v = arm_tips(self.case.tips)
        self.extra = [t for t in self.case.tips if t not in (self.h, self.v)]
        self.columns = columns(self.h, self.v, self.extra, self.case.has_faces)

    def solve(self, progress):
        sc = self.cfg["solver"]
        deadline = None if sc["time_limit"] is None else time.perf_counter() + sc["time_limit"]
        self.attempts = []
        while True:
            try:
                return self._ramp(progress, deadline)
            except Limit:
                raise
            except SolveError as err:
                if len(self.attempts) >= sc["tip_mesh_retries"] or not self._tip_mesh_limit(err):
                    raise
                self._retry_on_finer_tip_mesh(err, progress)

    def _ramp(self, progress, deadline):
        sc = self.cfg["solver"]

        def record(row):
            d = row_dict(row, self.h, self.v, self.extra)
            self.rows.append(d)
            if progress:
                gs = "  ".join(f"{k} = {d[k]:.4g}" for k in ("G_H", "G_V") if k in d)
                progress(f"λ = {d['stretch']:.4f}  force = {d['force']:.5g} N/mm  {gs}"
                         f"{' N/mm' if gs else ''}  Newton {d['newton_iterations']}  {d['wall_time']:.2f} s")

        self.case.ramp(case_keys.stretches(self.cfg), record, max_cutbacks=sc["max_cutbacks"],
                       deadline=deadline)

    def _tip_mesh_limit(self, err):
        """Did the ramp stop where the tip elements lose stability (a limit point of this tip
        mesh, not of the continuum problem)?"""
        ev = err.evidence
        return bool(ev and ev.near_singular and any(
            abs(complex(*ev.mode_at) - complex(*t.point)) <= self.geometry.r_plateau for t in self.case.tips))

    def _retry_on_finer_tip_mesh(self, err, progress):
        h = self.geometry.h_tip
        last = self.rows[-1]["stretch"] if self.rows else 1.0
        self.attempts.append({"h_tip": h, "last_stretch": last, "reason": err.reason})
        finer = float(f"{h * TIP_MESH_FACTOR:.6g}")
        if progress:
            progress(f"the tip mesh h_tip = {h:g} mm has a limit point at λ = {last:.4f} (its tip "
                     f"elements lose stability); solving again from λ = 1 on h_tip = {finer:g} mm")
        self.restart(dataclasses.replace(self.geometry, h_tip=finer),
                     self.work / f"mesh_tip{len(self.attempts)}.msh")

    def failure_reason(self, err):
        if not self.attempts:
            return err.reason
        before = ", ".join(f"h_tip = {a['h_tip']:g} mm at λ = {a['last_stretch']:.4f}" for a in self.attempts)
        return (f"{err.reason} (on h_tip = {self.geometry.h_tip:g} mm; the coarser tip meshes stopped "
                f"too: {before})")

    def ok_reason(self):
        if not self.attempts:
            return super().ok_reason()
        first = self.attempts[0]
        return (f"reached the last stretch on h_tip = {self.geometry.h_tip:g} mm; the given tip mesh "
                f"(h_tip = {first['h_tip']:g} mm) has a limit point at λ = {first['last_stretch']:.4f}")

    def write_fields(self, work):
        if self.cfg["output"]["fields"]:
            from ..fem import compat as C

            s = self.case.solver
            fields = [f for f in (s.displacement(), s.pressure()) if f is not None]
            for f, name in zip(fields, ("u", "p")):
                f.name = name
            C.write_function_xdmf(work / "fields.xdmf", self.domain.mesh, fields)

    def describe(self):
        t = self.case.tips
        return {"model": self.geometry.model, "units": UNITS, "dofs": self.case.solver.num_dofs(),
                "tips": [{"name": x.name, "point": list(x.point), "direction": list(x.direction),
                          "symmetry_factor": x.symmetry_factor, "r_max": x.r_max} for x in t],
                "timings": dict(self.case.solver.timings), "solver_stats": dict(self.case.solver.stats),
                "faces_overlap": bool(self.case.has_faces and any(r["min_face_gap"] < 0 for r in self.rows)),
                "tip_mesh": {"h_tip": self.geometry.h_tip, "retries": list(self.attempts)}}

    def destroy(self):
        self.case.destroy()


def run_jcurve(given, out_dir, mesh_path=None, progress=print, comm=MPI.COMM_WORLD):
    """Run the J-curve case `given` (partial mapping) into `out_dir`; returns the sidecar."""
    cfg = case_keys.resolve_jcurve(given)
    run = JCurveRun(cfg, case_keys.geometry(cfg), case_keys.material(cfg), comm)
    return execute(run, out_dir, mesh_path, progress)
