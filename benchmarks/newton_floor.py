"""Why Newton stopped early on nearly incompressible J-curves, and what the round-off floor test
changes. The quick J-curve of the cross crack (ν = 0.4995, D = 10, H = 1 mm, a = 0.1 mm,
h_tip = 0.0025 mm, 40 steps to λ = 2) is solved twice: with the floor test off
(`floor_factor=0`: converged only at rtol·|F₀| or atol·|F| of the first step, the previous
test) and on (the default, factor 10). For each, every Newton iteration is recorded (load,
iteration, |F|, |update|, the floor estimate |A δ| of `HyperelasticSolver._roundoff_floor`),
and at the last converged state of the run that stops: the floor, the first-step threshold
atol·|F| and the backward error of a linear solve.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/newton_floor.py

Writes results/newton_floor.csv (one row per run) and results/newton_floor_iterations.csv.
"""

import csv
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from solver.fem.domain import Domain
from solver.layer.geometry import LayerGeometry
from solver.layer.jcurve import LayerJCurve
from solver.layer.mesh import build_mesh
from solver.physics.materials import NeoHookean

HERE = Path(__file__).resolve().parent


def run(floor_factor, mesh):
    geom = LayerGeometry(D=10.0, H=1.0, crack="cross", a=0.1, h_tip=0.0025)
    case = LayerJCurve(geom, Domain.from_msh(mesh), NeoHookean(nu=0.4995), h_tip=0.0025,
                       floor_factor=floor_factor)
    s, iterations = case.solver, []
    test = s._converged

    def recording(snes, it, norms):
        reason = test(snes, it, norms)
        iterations.append({"floor_factor": floor_factor, "load": s.load.value.item(), "iteration": it,
                           "fnorm": norms[2], "update": norms[1], "floor": s._floor, "reason": int(reason)})
        return reason

    s.snes.setConvergenceTest(recording)
    t0 = time.perf_counter()
    rows, failure = case.run(list(1.0 + np.arange(1, 41) / 40.0))
    wall = time.perf_counter() - t0
    # the last converged state: its residual, the floor and a linear solve's backward error
    b, dx, r = s.b.duplicate(), s.b.duplicate(), s.b.duplicate()
    s.set_load(s.current_load)
    s._assemble_residual(s.snes, s.x, b)
    s._assemble_jacobian(s.snes, s.x, s.A, s.A)
    ksp = s.snes.getKSP()
    ksp.setOperators(s.A)
    ksp.solve(b, dx)
    s.A.mult(dx, r)
    r.axpy(-1.0, b)
    row = {"floor_factor": floor_factor, "status": "failed" if failure else "ok",
           "last_stretch": rows[-1].stretch, "wall_time": round(wall, 1),
           "newton_iterations": sum(x.newton_iterations for x in rows),
           "cutbacks": sum(x.cutbacks for x in rows), "floor_accepts": s.stats["floor_accepts"],
           "fnorm_last": b.norm(), "floor_last": s._floor, "atol_threshold": 1e-10 * s._r0,
           "linear_backward_error": r.norm() / max(b.norm(), 1e-300),
           "ratio_1.3": np.interp(1.3, [x.stretch for x in rows], [x.G["H"].mean / x.G["V"].mean for x in rows],
                                  right=np.nan),
           "reason": failure["reason"] if failure else ""}
    for v in (b, dx, r):
        v.destroy()
    case.destroy()
    print(row, flush=True)
    return row, iterations


def main():
    mesh = Path(tempfile.mkdtemp()) / "layer.msh"
    build_mesh(LayerGeometry(D=10.0, H=1.0, crack="cross", a=0.1, h_tip=0.0025), mesh)
    rows, its = [], []
    for factor in (0.0, 10.0):
        row, it = run(factor, mesh)
        rows.append(row)
        its += it
    out = HERE / "results"
    out.mkdir(exist_ok=True)
    for name, data in (("newton_floor.csv", rows), ("newton_floor_iterations.csv", its)):
        with open(out / name, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(data[0]))
            w.writeheader()
            w.writerows(data)
    print(f"wrote {out / 'newton_floor.csv'}")
    return 0


if __name__ == "__main__":
    from solver.fem.compat import quiet_jit_logging

    quiet_jit_logging()  # no gcc command lines from the form compiler
    sys.exit(main())
