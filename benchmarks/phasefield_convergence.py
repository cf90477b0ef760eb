"""Fig. 3(a)-type phase-field run under mesh refinement h/ε: force–stretch curve, initiation
stretch, staggered passes, wall time; optionally the finest level on to an arm growth of 2a.

Case: cross crack a = 0.1 mm, D/H = 10, neo-Hookean ν = 0.4995, G_c/μ = 0.1 mm, σ_ts = 1 MPa,
σ_hs = 2 MPa, ε = 0.02 mm (run defaults otherwise: η = 0.01, lagged switch, Anderson). λ steps
of 0.0005 from 1.014 so that the initiation stretch is resolved to 3 % of λ − 1. Each level
stops once an arm has grown by 0.05 mm. Writes benchmarks/results/phasefield_convergence.csv
(one row per level and λ) and .json (summary).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/phasefield_convergence.py [--to-2a]
"""

import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from solver.run.phasefield import run_phasefield

ROOT = Path(__file__).resolve().parents[1]
LEVELS = (1 / 3, 1 / 4, 1 / 5)
LAMS = [1.005, 1.01, 1.012] + list(np.round(np.arange(1.014, 1.0401, 0.0005), 5))


def case(h_over_eps, growth):
    return {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0},
            "material": {"nu": 0.4995},
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02,
                         "h_over_eps": h_over_eps},
            "stretches": {"values": LAMS}, "stop": {"arm_growth": growth},
            "output": {"fields": False, "picture": False}}


def main():
    out = ROOT / "benchmarks" / "results"
    frames, summary = [], {"case": case(None, 0.05), "levels": []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in LEVELS:
            t0 = time.perf_counter()
            side = run_phasefield(case(r, 0.05), Path(tmp) / f"h{r:.3f}", progress=None)
            df = pd.read_csv(Path(tmp) / f"h{r:.3f}" / "history.csv")
            df.insert(0, "h_over_eps", r)
            frames.append(df)
            first = side["first_growth"]
            summary["levels"].append({"h_over_eps": r, "h_paths": side["h_paths"],
                                      "cells": side["mesh"]["n_cells"], "status": side["status"],
                                      "stopped": side["reason"], "first_growth": first,
                                      "passes": int(df.passes.sum()),
                                      "wall_time_s": round(time.perf_counter() - t0, 1)})
            print(summary["levels"][-1], flush=True)
        if "--to-2a" in sys.argv:
            t0 = time.perf_counter()
            side = run_phasefield(case(LEVELS[-1], 0.2), Path(tmp) / "to2a", progress=print)
            summary["to_2a"] = {"h_over_eps": LEVELS[-1], "status": side["status"],
                                "stopped": side["reason"], "last_stretch": side["last_stretch"],
                                "wall_time_s": round(time.perf_counter() - t0, 1)}
            print(summary["to_2a"], flush=True)
    hist = pd.concat(frames)
    hist.to_csv(out / "phasefield_convergence.csv", index=False)
    # the two finest levels on their common converged stretches, before the first growth
    a, b = (hist[hist.h_over_eps == r].set_index("stretch") for r in LEVELS[-2:])
    common = a.index.intersection(b.index)
    pre = [s for s in common if a.loc[s, "leading_arm"] == "none" and b.loc[s, "leading_arm"] == "none"]
    dF = (a.loc[pre, "force"] - b.loc[pre, "force"]).abs() / b.loc[pre, "force"].abs()
    summary["finest_two"] = {"max_force_rel_diff_before_growth": float(dF.max()),
                             "initiation_stretch": [lv["first_growth"]["stretch"] if lv["first_growth"] else None
                                                    for lv in summary["levels"][-2:]]}
    s1, s2 = summary["finest_two"]["initiation_stretch"]
    if s1 and s2:
        summary["finest_two"]["initiation_rel_diff_of_lambda_minus_1"] = abs(s1 - s2) / (s2 - 1.0)
    (out / "phasefield_convergence.json").write_text(json.dumps(summary, indent=1, default=str))
    print(json.dumps(summary["finest_two"], indent=1))


if __name__ == "__main__":
    from solver.fem.compat import quiet_jit_logging

    quiet_jit_logging()  # no gcc command lines from the form compiler
    main()
