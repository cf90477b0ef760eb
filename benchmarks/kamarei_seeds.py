"""The first force peak of the Kamarei, Kumar & Lopez-Pamies (2024) poker chip, quoted with the
scatter that the random strength field gives it.

Case: `config/kamarei2024-pokerchip.yaml` (plane strain, linear silicone, D/H = 40, σ_hs
scattered by ±10 % over 0.1 mm patches) at h/ε = 1/3, λ to 1.025 in steps of 0.0005 (the peak
lies near λ = 1.019), up to 600 staggered passes per step, for several seeds of the scatter. The config's refined lines (the
mid-plane over x ≤ 4 mm, and across the thickness at the weak patch of seed 2024) are kept for
every seed: the peak comes with nucleation, before the crack leaves them. Each run is one
`solver.run.phasefield` call in a process pool of --jobs workers. Writes
benchmarks/results/kamarei_seeds.csv: per seed the peak force of the half width (their
convention, N/mm), its λ, whether the force fell below 90 % of it afterwards, where z is
smallest just after the peak (the nucleation site, mm), status, passes, wall time and reason;
rows of seeds not named in --seeds are kept.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/kamarei_seeds.py [--seeds 2024 1 2 3 4] [--jobs 2]
"""

import argparse
import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results" / "kamarei_seeds.csv"


def case(seed):
    c = yaml.safe_load((ROOT / "config" / "kamarei2024-pokerchip.yaml").read_text())
    c["fracture"].update(h_over_eps=1.0 / 3.0, sigma_hs_scatter={"amplitude": 0.1, "patch": 0.1, "seed": seed})
    c["stretches"] = {"stop": 1.025, "num": 50}
    c["output"] = {"fields": False, "picture": False}
    # the nucleation step is unstable (the crack runs at fixed load): up to 600 passes, as the
    # workflow gives the Fig. 1(c) disc
    c["solver"] = {"max_passes": 600}
    return c


def run(seed):
    from solver.fem.compat import quiet_jit_logging
    from solver.run.phasefield import run_phasefield

    quiet_jit_logging()
    out = Path(tempfile.mkdtemp()) / f"seed{seed}"
    side = run_phasefield(case(seed), out, progress=None)
    h = pd.read_csv(out / "history.csv")
    i = int(h.force.idxmax())
    dropped = bool((h.force.iloc[i + 1:] < 0.9 * h.force.iloc[i]).any())
    return {"seed": seed, "peak_half_width": float(h.force.iloc[i]) / 2.0, "stretch_at_peak": float(h.stretch.iloc[i]),
            "peak_passed": dropped, "min_z_x": float(h.min_z_x.iloc[min(i + 1, len(h) - 1)]),
            "min_z_y": float(h.min_z_y.iloc[min(i + 1, len(h) - 1)]), "status": side["status"],
            "last_stretch": side["last_stretch"], "passes": int(h.passes.sum()),
            "wall_time": round(side["wall_time"], 1), "reason": side["reason"][:300]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", nargs="*", type=int, default=[2024, 1, 2, 3, 4])
    ap.add_argument("--jobs", type=int, default=2)
    args = ap.parse_args()
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run, args.seeds))
    t = pd.DataFrame(rows)
    if OUT.exists():          # the rows of seeds not run now are kept
        old = pd.read_csv(OUT)
        t = pd.concat([old[~old.seed.isin(args.seeds)], t]).reset_index(drop=True)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    t.to_csv(OUT, index=False)
    print(t.to_string(index=False))
    p = t.peak_half_width[t.peak_passed]          # the runs that passed their peak
    print(json.dumps({"peak_mean": round(float(p.mean()), 3), "peak_std": round(float(p.std(ddof=1)), 3),
                      "peak_min": round(float(p.min()), 3), "peak_max": round(float(p.max()), 3),
                      "spread_percent": round(float(100 * (p.max() - p.min()) / p.mean()), 1),
                      "stretch_range": [float(np.min(t.stretch_at_peak[t.peak_passed])),
                                        float(np.max(t.stretch_at_peak[t.peak_passed]))],
                      "seeds_past_peak": int(t.peak_passed.sum()), "seeds": len(t)}))


if __name__ == "__main__":
    main()
