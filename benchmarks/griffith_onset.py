"""At which energy release rate does a phase-field pre-crack start to run? (J ≈ G_c check)

The set-up is `tests/helpers.py: griffith_onset`: a dead-loaded centre-cracked plane-strain strip
(2a/W = 0.25, neo-Hookean, ν = 0.3) with G (Tada, checked against the J-integral of the cut to
0.07 %) raised in steps of 0.01 G_c from 0.9 G_c; the onset lies between the last step that
holds and the first step at which the crack runs. Models: the strength-based Drucker–Prager
nucleation (material length ℓ = 3G_cE/(8σ_ts²) = ell·ε) or classical AT1 (whose discrete
toughness G_c (1 + 3h/(8ε)) is the reference); pre-cracks: the clean geometric cut, or the cut
with its AT1 damage profile ("profiled"). Appends to benchmarks/results/griffith_onset.csv.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/griffith_onset.py [eps ...]
        [--model drucker-prager|none] [--precrack geometric|profiled] [--ell L] [--eta E]
"""

import argparse
import csv
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from helpers import griffith_onset  # noqa: E402

FIELDS = ["model", "precrack", "eps", "eps_over_a", "ell_over_eps", "eta", "h", "run_over_h", "G_last_held",
          "G_ran", "reference_toughness_over_Gc", "wall_time_s", "date"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("eps", type=float, nargs="*", default=[0.1, 0.05, 0.025])
    ap.add_argument("--model", default="drucker-prager", choices=("drucker-prager", "none"))
    ap.add_argument("--precrack", default="geometric", choices=("geometric", "profiled"))
    ap.add_argument("--ell", type=float, default=5.0, help="material length / ε (default 5)")
    ap.add_argument("--eta", type=float, default=1e-2, help="residual stiffness η (default 0.01)")
    ap.add_argument("--start", type=float, default=0.9, help="first G/G_c of the 0.01 steps")
    ap.add_argument("--run", type=float, default=2.0, help="growth that counts as running, in "
                    "units of h (default 2)")
    args = ap.parse_args()
    out = ROOT / "benchmarks" / "results" / "griffith_onset.csv"
    steps = list(np.round(np.arange(args.start, 1.8, 0.01), 4))
    ratios = [g for g in (0.25, 0.5, 0.7) if g < steps[0]] + steps
    for eps in args.eps:
        t0 = time.perf_counter()
        with tempfile.TemporaryDirectory() as tmp:
            last, ran, tough = griffith_onset(Path(tmp), eps, ratios, args.model, args.precrack,
                                              args.ell, args.eta, run_length=args.run * eps / 5,
                                              progress=print)
        row = {"model": args.model, "precrack": args.precrack, "eps": eps, "eps_over_a": eps,
               "ell_over_eps": args.ell if args.model != "none" else "", "eta": args.eta,
               "h": eps / 5, "run_over_h": args.run, "G_last_held": last, "G_ran": ran,
               "reference_toughness_over_Gc": round(tough / 1e-3, 4),
               "wall_time_s": round(time.perf_counter() - t0, 1), "date": time.strftime("%Y-%m-%d")}
        print(row, flush=True)
        new = not out.exists() or out.read_text().splitlines()[0] != ",".join(FIELDS)
        with open(out, "w" if new else "a", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            if new:
                w.writeheader()
            w.writerow(row)
    print("wrote", out)


if __name__ == "__main__":
    main()
