"""The coupled Newton on (u, p, z) (`solver.monolithic_after`) against the staggered passes
alone, on the Fig. 3(a) runs of config.yaml at the quick fidelity (cross crack a = 0.1 mm,
D/H = 10, G_c = 0.1 N/mm, ε = 0.02 mm, h = ε/3), each to an arm growth of a = 0.1 mm:

* ν = 0.4995: the vertical arm grows stably, each step converges in 7–30 passes;
* ν = 0.25: the horizontal arm runs unstably at λ = 1.33 (the step that the staggered passes
  follow about one element per three passes).

The coupled Newton is tried after `after` passes of a step that has not converged (and as
many after each success, twice as many after each failure). Writes
benchmarks/results/monolithic_newton.csv: per run the status, wall time, staggered passes, u
and z Newton iterations, coupled Newton attempts / converged / iterations / time, and the force
and broken extents of the last tabled step (the check that both reach the same states).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/monolithic_newton.py
"""

import tempfile
import time
from pathlib import Path

import pandas as pd

from arm_growth_2a import case
from solver.run.phasefield import run_phasefield

ROOT = Path(__file__).resolve().parents[1]
RUNS = {  # name: (ν, monolithic_after)
    "nu0.4995-staggered": (0.4995, None),
    "nu0.4995-coupled-after-5": (0.4995, 5),
    "nu0.25-staggered": (0.25, None),
    "nu0.25-coupled-after-10": (0.25, 10),
}


def main():
    rows = []
    for name, (nu, after) in RUNS.items():
        c = case("fig3", {"material.nu": nu}, {"stop.arm_growth": 0.1, "solver.time_limit": None,
                                               "solver.monolithic_after": after})
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            side = run_phasefield(c, Path(tmp) / "run", progress=None)
            wall = time.perf_counter() - t0
            hist = pd.read_csv(Path(tmp) / "run" / "history.csv")
        st, mono = side["stats"], side["stats"].get("monolithic", {})
        last = hist.iloc[-1]
        rows.append({"run": name, "nu": nu, "monolithic_after": after, "status": side["status"],
                     "wall_s": round(wall, 1), "passes": st["passes"], "u_newton": st["u_newton"],
                     "z_newton": st["z_newton"], "coupled_attempts": mono.get("attempts", 0),
                     "coupled_converged": mono.get("converged", 0),
                     "coupled_iterations": mono.get("iterations", 0),
                     "coupled_s": round(side["timings"].get("monolithic", 0.0), 1),
                     "last_stretch": last["stretch"], "force": last["force"],
                     "growth_H": last["growth_H"], "growth_V": last["growth_V"],
                     "reason": side["reason"]})
        print(rows[-1], flush=True)
    out = ROOT / "benchmarks" / "results" / "monolithic_newton.csv"
    pd.DataFrame(rows).to_csv(out, index=False)
    print("wrote", out)


if __name__ == "__main__":
    main()
