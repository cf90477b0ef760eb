"""Strong scaling of one large J-curve case and one phase-field case on 1, 2, ... MPI ranks,
and the check that they give the same numbers.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/scaling.py [--ranks 1 2]

J-curve: cross crack, D/H = 20 (D = 20 mm, H = 1 mm), ν = 0.4995, mixed, h_tip = 0.0005 mm
and h_max = 0.02 mm (a fine mesh everywhere: about 10^5 DOFs), 6 λ steps to 1.03. Phase field: the Fig. 3(a) ν = 0.4995 run at h/ε = 1/5, λ = 1.005 … 1.016
(damage near the tips, before growth). Each runs through the CLI under `mpirun -n N` (as root
the Open MPI variables of scripts/test.sh are needed). Recorded: wall time of the whole run,
solver time, DOFs, the last force and G (J-curve) or min z (phase field) and their deviation
from the 1-rank run. Writes benchmarks/results/scaling.csv and scaling.png.
On a cluster the same command with --ranks 1 2 4 8 16 (one node) gives the strong-scaling
curve there; MUMPS, the direct solver, is what limits it.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"
PY = str(ROOT / ".venv" / "bin" / "python")

CASES = {
    "jcurve": {"geometry": {"crack": "cross", "D": 20.0, "H": 1.0, "a": 0.1, "h_tip": 0.0005,
                            "h_max": 0.02},
               "material": {"nu": 0.4995}, "stretches": {"stop": 1.03, "num": 6}},
    "phasefield": {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0},
                   "material": {"nu": 0.4995},
                   "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02,
                                "h_over_eps": 0.2},
                   "stretches": {"values": [1.005, 1.01, 1.012, 1.014, 1.016]},
                   "output": {"fields": False, "picture": False}},
}


def run(kind, ranks, tmp):
    cfg = Path(tmp) / f"{kind}.yaml"
    cfg.write_text(yaml.safe_dump(CASES[kind]))
    out = Path(tmp) / f"{kind}_{ranks}"
    env = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_btl": "^tcp", "OPENBLAS_NUM_THREADS": "1"}
    cmd = (["mpirun", "-n", str(ranks)] if ranks > 1 else []) + [PY, "-m", "solver", kind, "--config",
                                                                 str(cfg), "--out", str(out), "--quiet"]
    rc = subprocess.run(cmd, env=env, timeout=3600).returncode
    side = json.loads((out / f"{kind}.json").read_text())
    if rc != 0:
        print(f"{kind} on {ranks} ranks: exit {rc}, status {side['status']}", flush=True)
    table = pd.read_csv(out / ("jcurve.csv" if kind == "jcurve" else "history.csv"))
    last = table.iloc[-1]
    row = {"kind": kind, "ranks": ranks, "status": side["status"], "wall_time": side["wall_time"],
           "solver_time": sum(v for v in side.get("timings", {}).values() if isinstance(v, (int, float))),
           "dofs": side.get("dofs"), "cells": side["mesh"].get("n_cells"), "force": last.force}
    row.update({"G_V": last.G_V} if kind == "jcurve" else {"min_z": last.min_z})
    return row


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    args = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for kind in CASES:
            for n in args.ranks:
                rows.append(run(kind, n, tmp))
                print(rows[-1], flush=True)
    df = pd.DataFrame(rows)
    for kind in CASES:
        sel = df.kind == kind
        base = df[sel & (df.ranks == min(args.ranks))].iloc[0]
        df.loc[sel, "speedup"] = base.wall_time / df.loc[sel, "wall_time"]
        key = "G_V" if kind == "jcurve" else "min_z"
        df.loc[sel, "deviation"] = (df.loc[sel, key] / base[key] - 1).abs()
        df.loc[sel, "force_deviation"] = (df.loc[sel, "force"] / base.force - 1).abs()
    OUT.mkdir(parents=True, exist_ok=True)
    df.to_csv(OUT / "scaling.csv", index=False)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 4), layout="constrained")
    for kind in CASES:
        d = df[df.kind == kind]
        ax.plot(d.ranks, d.speedup, "o-", label=kind)
    ax.plot(args.ranks, [r / min(args.ranks) for r in args.ranks], "k:", label="ideal")
    ax.set_xlabel("MPI ranks")
    ax.set_ylabel("speed-up (wall time)")
    ax.legend()
    fig.savefig(OUT / "scaling.png", dpi=130)
    print(df.to_string(index=False))


if __name__ == "__main__":
    sys.exit(main())
