"""Staggered phase-field iterations: passes and time with and without Anderson acceleration.

Case: quarter of a 10 mm wide, 10 mm tall plane-strain strip with a centre crack 2a = 2 mm
under a nominal traction σ, neo-Hookean μ = 1 MPa, ν = 0.3, G_c = 1e-3 N/mm, ε = 0.05 mm,
h = ε/5 along the growth path, strengths with material length 3G_cE/(8σ_ts²) = 5ε,
σ_hs = 1.5σ_ts. σ rises from 0.5 to 1.0 of the Griffith load in steps of 0.05: the tip damage
zone grows, the crack has not yet advanced. Each variant runs in this process, one after the
other. Writes benchmarks/results/staggered_acceleration.csv.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/staggered_acceleration.py
"""

import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from helpers import layer_domain, tada_griffith  # noqa: E402

from solver.fem.conditions import Dirichlet, Traction  # noqa: E402
from solver.physics.materials import NeoHookean  # noqa: E402
from solver.physics.nucleation import DruckerPragerNucleation, Strength  # noqa: E402
from solver.fem.phasefield import PhaseFieldSolver  # noqa: E402
from solver.physics.fracture import PhaseFieldModel  # noqa: E402


def run(acceleration, tmp):
    eps, a, Gc = 0.05, 1.0, 1e-3
    h = eps / 5
    mat = NeoHookean(mu=1.0, nu=0.3)
    sts = np.sqrt(3 * Gc * mat.youngs_modulus / (8 * 5 * eps))
    geom, dom = layer_domain(tmp, D=10.0, H=10.0, crack="horizontal", a=a, h_tip=h, h_max=0.5,
                             r_tip=0.1, refine_paths=((a, 0, a + 1.0, 0, h),))
    nuc = DruckerPragerNucleation(mat, Strength.from_values(sts, sigma_hs=1.5 * sts), Gc, eps, h)
    sig_c = np.sqrt(Gc / tada_griffith(1.0, a, 10.0, mat))
    pf = PhaseFieldSolver(dom, PhaseFieldModel(mat, nuc, eta=1e-5), [Dirichlet("sym_x", 0), Dirichlet("sym_y", 1)],
                          tractions=[Traction("top", (0.0, 1.0))], acceleration=acceleration,
                          switch="implicit")   # as measured for docs/phasefield.md
    rows = []
    t0 = time.perf_counter()

    def record(t, st):
        rows.append({"variant": acceleration, "load": t / sig_c, "passes": st.newton_iterations,
                     "step_time": st.wall_time, "min_z": pf.min_z(),
                     "dissipated": pf.energies()["dissipated"]})
        print(f"{acceleration:9s} σ/σ_c = {t / sig_c:.2f}  passes {st.newton_iterations:4d}  "
              f"{st.wall_time:6.1f} s  min z {rows[-1]['min_z']:.4f}", flush=True)

    pf.ramp(list(sig_c * np.arange(0.5, 1.0001, 0.05)), record)
    total = time.perf_counter() - t0
    stats = dict(pf.stats, wall_time=total, cells=dom.statistics()["n_cells"])
    pf.destroy()
    return rows, stats


def main():
    import pandas as pd

    tmp = tempfile.mkdtemp()
    all_rows, summary = [], []
    for variant in ("none", "anderson"):
        rows, stats = run(variant, tmp)
        all_rows += rows
        summary.append({"variant": variant, **stats})
    out = ROOT / "benchmarks" / "results"
    out.mkdir(parents=True, exist_ok=True)
    pd.DataFrame(all_rows).to_csv(out / "staggered_acceleration.csv", index=False)
    print(pd.DataFrame(summary).to_string(index=False))


if __name__ == "__main__":
    from solver.fem.compat import quiet_jit_logging

    quiet_jit_logging()  # no gcc command lines from the form compiler
    main()
