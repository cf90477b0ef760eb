"""At which energy release rate does a phase-field pre-crack start to run? (J ≈ G_c check)

Case: quarter of an 8 mm × 8 mm plane-strain strip with a centre crack 2a = 2 mm under a dead
nominal traction σ, neo-Hookean μ = 1 MPa, ν = 0.3, G_c = 1e-3 N/mm, σ_hs = 1.5σ_ts with the
material length 3G_cE/(8σ_ts²) = 5ε, h = ε/5 along the growth path, η = 0.01. G is Tada's
(verified against the J-integral of the pre-crack to 0.07 %, tests/test_jintegral.py). σ rises
in steps of 0.01 G_c from 0.9 G_c; under dead load the crack runs through the strip at the first
step past its onset, so the onset lies between the last converged step and the step that does
not converge. Writes benchmarks/results/griffith_onset.csv.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/griffith_onset.py [eps ...] [--ell L] [--eta E]
"""

import csv
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from helpers import layer_domain, tada_griffith  # noqa: E402

from solver.elasticity import Dirichlet, Traction  # noqa: E402
from solver.errors import SolveError  # noqa: E402
from solver.materials import NeoHookean  # noqa: E402
from solver.nucleation import DruckerPragerNucleation, Strength  # noqa: E402
from solver.phasefield import PhaseFieldSolver  # noqa: E402

A, GC, WIDTH = 1.0, 1e-3, 8.0


def onset(eps, tmp, eta=1e-2, ell=5.0):
    """(last G/G_c reached without the crack running, first G/G_c at which it ran, min z before,
    wall time s); ell is the material length 3G_cE/(8σ_ts²) in units of ε."""
    h = eps / 5
    mat = NeoHookean(mu=1.0, nu=0.3)
    sts = np.sqrt(3 * GC * mat.youngs_modulus / (8 * ell * eps))
    geom, dom = layer_domain(tmp, D=WIDTH, H=WIDTH, crack="horizontal", a=A, h_tip=h, h_max=0.5,
                             r_tip=0.2, refine_paths=((A, 0, A + 0.6, 0, h),))
    nuc = DruckerPragerNucleation(mat, Strength.from_values(sts, sigma_hs=1.5 * sts), GC, eps, h)
    sig_c = np.sqrt(GC / tada_griffith(1.0, A, WIDTH, mat))
    pf = PhaseFieldSolver(dom, mat, nuc, [Dirichlet("sym_x", 0), Dirichlet("sym_y", 1)],
                          tractions=[Traction("top", (0.0, 1.0))], switch="lagged", eta=eta)
    t0 = time.perf_counter()
    ratios = [0.25, 0.5, 0.7, 0.8] + list(np.round(np.arange(0.90, 1.40, 0.01), 4))
    last, ran, zmin = None, None, 1.0
    for g in ratios:
        try:
            pf.solve(np.sqrt(g) * sig_c)
        except SolveError:
            ran = g
            break
        grown = pf.broken_extent()[0] - A
        if grown > 2 * h:      # growth that converged (stable growth): counts as running
            ran = g
            break
        last, zmin = g, pf.min_z()
        print(f"  eps {eps}: G/Gc = {g:.2f} converged, min z {zmin:.3f}", flush=True)
    pf.destroy()
    return last, ran, zmin, time.perf_counter() - t0


def main():
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("eps", type=float, nargs="*", default=[0.1, 0.05, 0.025])
    ap.add_argument("--ell", type=float, default=5.0, help="material length / ε (default 5)")
    ap.add_argument("--eta", type=float, default=1e-2, help="residual stiffness η (default 0.01)")
    ap.add_argument("--out", default="griffith_onset.csv", help="file in benchmarks/results/")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for eps in args.eps:
            last, ran, zmin, wall = onset(eps, Path(tmp) / f"e{eps}", args.eta, args.ell)
            rows.append({"eps": eps, "eps_over_a": eps / A, "ell_over_eps": args.ell,
                         "eta": args.eta, "h": eps / 5, "G_last_converged": last,
                         "G_ran": ran, "min_z_before": zmin, "wall_time_s": round(wall, 1)})
            print(rows[-1], flush=True)
    out = ROOT / "benchmarks" / "results" / args.out
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("wrote", out)


if __name__ == "__main__":
    main()
