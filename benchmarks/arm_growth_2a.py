"""The performance target: one Fig. 3(a)-type run (cross crack, D/H = 10) until an
arm has grown by 2a, in under 10 minutes on this 2-core machine.

Case: the Fig. 3(a) runs of config.yaml at the quick fidelity, taken from it (cross crack
a = 0.1 mm, D = 10 mm, H = 1 mm, neo-Hookean μ = 1 MPa, G_c = 0.1 N/mm, σ_ts = 1 MPa,
σ_hs = 2 MPa, ε = 0.02 mm, 40 λ steps) with stop.arm_growth = 2a = 0.2 mm and a time limit of
600 s (the target), for
ν = 0.25 and 0.4995 at the quick fidelity h/ε = 1/3, and for ν = 0.4995 also at h/ε = 1/5 and
with the bulk term degraded only in tension (`fracture.volumetric: tension`) and with the
cp line search in the u Newton (`solver.linesearch: cp`; also at h/ε = 1/3, and at h/ε = 1/5
with a z update halved after 15 u Newton iterations, `solver.pass_newton: 15`) or with the
coupled Newton after 5 passes of a step (`solver.monolithic_after: 5`, at h/ε = 1/5) or with
the u solve of a new step started from the secant predictor (`solver.predictor: secant`, at
h/ε = 1/5), and the
vertical-only crack of Fig. 2(c, d) (λ to 1.1) with and without that split. Each run is one
`solver.run.phasefield` call in this process, one after the other. Writes
benchmarks/results/arm_growth_2a.csv (one row per run: status, wall time, λ and time at arm
growths a and 2a, passes, Newton iterations, time in the u and z solves) and
arm_growth_2a_history.csv (the histories, for the force difference between the variants);
rows of runs not named in --only are kept.

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/arm_growth_2a.py [--only NAME ...]
        [--time-limit S]   (S instead of 600 s, to see where a run ends beyond the target)
"""

import argparse
import json
import tempfile
from pathlib import Path

import pandas as pd
import yaml

from solver.cases import study as S
from solver.run.phasefield import run_phasefield

ROOT = Path(__file__).resolve().parents[1]
A = 0.1
TARGET = 600.0   # s: the wall-time target, each run's default limit
RUNS = {  # name: (study of config.yaml, its case, changes)
    "nu0.25": ("fig3", {"material.nu": 0.25}, {}),
    "nu0.4995": ("fig3", {"material.nu": 0.4995}, {}),
    "nu0.4995-tension": ("fig3", {"material.nu": 0.4995}, {"fracture.volumetric": "tension"}),
    "nu0.4995-h/5": ("fig3", {"material.nu": 0.4995}, {"fracture.h_over_eps": 0.2}),
    "nu0.4995-h/5-tension": ("fig3", {"material.nu": 0.4995},
                             {"fracture.h_over_eps": 0.2, "fracture.volumetric": "tension"}),
    "nu0.4995-cp": ("fig3", {"material.nu": 0.4995}, {"solver.linesearch": "cp"}),
    "nu0.4995-h/5-cp": ("fig3", {"material.nu": 0.4995},
                        {"fracture.h_over_eps": 0.2, "solver.linesearch": "cp"}),
    "nu0.4995-h/5-cp-budget15": ("fig3", {"material.nu": 0.4995},
                                 {"fracture.h_over_eps": 0.2, "solver.linesearch": "cp", "solver.pass_newton": 15}),
    "nu0.4995-h/5-coupled": ("fig3", {"material.nu": 0.4995},
                             {"fracture.h_over_eps": 0.2, "solver.monolithic_after": 5}),
    "nu0.4995-h/5-secant": ("fig3", {"material.nu": 0.4995},
                            {"fracture.h_over_eps": 0.2, "solver.predictor": "secant"}),
    "vertical": ("fig2", {"geometry.crack": "vertical"}, {"fracture.volumetric": "all"}),
    "vertical-tension": ("fig2", {"geometry.crack": "vertical"}, {}),
}


def case(study, which, changes, time_limit=TARGET):
    """The case of `study` in config.yaml (quick fidelity) matching `which`, run to 2a within
    `time_limit` s, with `changes` (dotted keys)."""
    config = yaml.safe_load((ROOT / "config.yaml").read_text())
    cases = S.expand(config["phasefield"][study], config["fidelities"]["quick"], study, "phasefield")
    (c,) = [c for c in cases if all(S.get_dotted(c, k) == v for k, v in which.items())]
    for k, v in {"stop.arm_growth": 2 * A, "solver.time_limit": time_limit, "output.fields": False,
                 "output.picture": False, **changes}.items():
        S.set_dotted(c, k, v)
    return c


def first_reaching(hist, growth):
    """(λ, cumulative step time s) of the first step whose leading arm has grown by `growth`."""
    lead = hist[["growth_H", "growth_V"]].max(axis=1)
    hit = hist[lead >= growth - 1e-9]
    if hit.empty:
        return None, None
    i = hit.index[0]
    return float(hist.stretch[i]), float(hist.wall_time.loc[:i].sum())


def summary(name, out, time_limit):
    """(row of arm_growth_2a.csv, history) of the run `name` written to `out`."""
    side = json.loads((out / "phasefield.json").read_text())
    hist = pd.read_csv(out / "history.csv")
    lam_a, t_a = first_reaching(hist, A)
    lam_2a, t_2a = first_reaching(hist, 2 * A)
    lead = hist[["growth_H", "growth_V"]].max(axis=1)
    row = {"run": name, "status": side["status"], "stopped": side["reason"],
           "time_limit": time_limit,
           "wall_time": side["wall_time"], "cells": side["mesh"]["n_cells"],
           "h_path": side["h_paths"], "leading_arm": hist.leading_arm.iloc[-1],
           "max_growth": float(lead.max()), "last_stretch": side["last_stretch"],
           "stretch_1a": lam_a, "time_1a": t_a, "stretch_2a": lam_2a, "time_2a": t_2a,
           **{k: side["stats"][k] for k in ("passes", "u_newton", "z_newton", "z_halvings")},
           "time_u": side["timings"]["u"], "time_z": side["timings"]["z"]}
    return row, hist.assign(run=name)


def store(rows, hists):
    """Write the rows and histories; rows of runs not redone are kept, so that subsets can be
    run one after the other."""
    names = [r["run"] for r in rows]
    res = ROOT / "benchmarks" / "results"
    res.mkdir(parents=True, exist_ok=True)
    for name, new in (("arm_growth_2a.csv", pd.DataFrame(rows)),
                      ("arm_growth_2a_history.csv", pd.concat(hists))):
        path = res / name
        old = pd.read_csv(path) if path.exists() else None
        table = new if old is None else pd.concat([old[~old.run.isin(names)], new])
        if "time_limit" in table:  # rows from before the option ran with the 600 s target
            table["time_limit"] = table["time_limit"].fillna(TARGET)
        table.to_csv(path, index=False)
    print(pd.read_csv(res / "arm_growth_2a.csv")[["run", "status", "wall_time", "max_growth",
                                                  "stretch_2a", "time_2a"]].to_string(index=False))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", nargs="*", choices=list(RUNS), default=list(RUNS))
    ap.add_argument("--time-limit", type=float, default=TARGET,
                    help="wall-time limit of each run, s (default 600, the target)")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp())
    rows, hists = [], []
    for name in args.only:
        out = tmp / name.replace("/", "_")
        run_phasefield(case(*RUNS[name], time_limit=args.time_limit), out,
                       progress=lambda s, n=name: print(n, s, flush=True))
        row, hist = summary(name, out, args.time_limit)
        rows.append(row)
        hists.append(hist)
        print(row, flush=True)
    store(rows, hists)


if __name__ == "__main__":
    from solver.fem.compat import quiet_jit_logging

    quiet_jit_logging()  # no gcc command lines from the form compiler
    main()
