"""Run time against error of the J-curves and of the phase-field runs, the basis of the `quick`
and `paper` fidelities (config.yaml). One command:

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/error_vs_time.py [--part jcurve|phasefield|all]

J-curves (cross crack, D/H = 10, ν = 0.4995, a = 0.1 mm, mixed unless stated): tip element size
h_tip ∈ {0.005, 0.0025, 0.00125}, the number of λ steps to 1.08 ∈ {10, 20, 40, 80}, Newton
tolerance rtol = atol ∈ {1e-6, 1e-10}, and P2 at h_tip = 0.0025. Reference: mixed,
h_tip = 0.000625, 80 steps, 1e-10.
Errors: the largest relative error of G^H, G^V over λ ∈ {1.02, 1.04, 1.06} (tables
interpolated linearly, as the workflow does), and the
error of λ_c − 1 where max(G^H, G^V) reaches G_c = 0.1 N/mm (the failure-mode map's number).

Phase field (the Fig. 3(a) ν = 0.4995 run, G_c/μ = 0.1 mm): h/ε ∈ {1/3, 1/4, 1/5} × λ steps
Δλ ∈ {0.002, 0.001, 0.0005} from 1.01, until an arm has grown by 0.02 mm. Reference: h/ε = 1/5,
Δλ = 0.0005. Errors: initiation stretch (first λ at which an arm grows) relative to λ − 1, and
the force at λ = 1.014 (before growth).

Wall time is the whole run inside this process (meshing, set-up, solve; forms already
compiled by a warm-up run). Writes benchmarks/results/error_vs_time_{jcurve,phasefield}.csv and
error_vs_time.png (log–log, the error–time frontier drawn, the fidelities marked).
"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "benchmarks" / "results"
sys.path.insert(0, str(ROOT / "src"))

from solver.layer.critical import critical_stretch  # noqa: E402
from solver.run.jcurve import run_jcurve  # noqa: E402
from solver.run.phasefield import run_phasefield  # noqa: E402

LAM_CHECK = [1.02, 1.04, 1.06]   # within the range of every run but the failing P2 one
GC = 0.1


def jcase(h_tip, num, tol, formulation="mixed"):
    return {"geometry": {"crack": "cross", "D": 10.0, "H": 1.0, "a": 0.1, "h_tip": h_tip},
            "material": {"nu": 0.4995}, "formulation": formulation,
            "stretches": {"stop": 1.08, "num": num},
            "solver": {"rtol": tol, "atol": tol, "time_limit": 900}}


def run_j(tmp, **kw):
    t0 = time.perf_counter()
    side = run_jcurve(jcase(**kw), Path(tmp) / "jc", progress=None)
    wall = time.perf_counter() - t0
    return side, pd.read_csv(Path(tmp) / "jc" / "jcurve.csv"), wall


def jcurve_part(tmp):
    run_j(tmp, h_tip=0.005, num=4, tol=1e-10)      # warm-up: compile the forms once
    ref_side, ref, ref_wall = run_j(tmp, h_tip=0.000625, num=80, tol=1e-10)
    print("reference:", ref_side["status"], "up to λ =", ref.stretch.max(), flush=True)
    if ref.stretch.max() < LAM_CHECK[-1] - 1e-9:
        sys.exit(f"the reference stopped at λ = {ref.stretch.max():.4f} < {LAM_CHECK[-1]}")
    lc_ref = critical_stretch(ref, GC)[0]
    g_ref = {c: np.interp(LAM_CHECK, ref.stretch, ref[c]) for c in ("G_H", "G_V")}
    grid = [dict(h_tip=h, num=n, tol=t) for h in (0.005, 0.0025, 0.00125) for n in (10, 20, 40, 80)
            for t in (1e-6, 1e-10)] + [dict(h_tip=0.0025, num=40, tol=1e-10, formulation="p2")]
    rows = [{"h_tip": 0.000625, "num": 80, "tol": 1e-10, "formulation": "mixed", "status": "ok",
             "wall_time": ref_wall, "err_G": 0.0, "err_lambda_c": 0.0, "reference": True}]
    for kw in grid:
        side, t, wall = run_j(tmp, **kw)
        reached = t.stretch.max() >= LAM_CHECK[-1] - 1e-9 if len(t) else False
        err_g = max(np.max(np.abs(np.interp(LAM_CHECK, t.stretch, t[c]) / g_ref[c] - 1)) for c in g_ref) \
            if reached else np.nan
        lc = critical_stretch(t, GC)[0] if len(t) else np.nan
        rows.append({**{"formulation": "mixed", **kw}, "status": side["status"], "wall_time": wall,
                     "err_G": err_g, "err_lambda_c": abs(lc - lc_ref) / (lc_ref - 1), "reference": False})
        print(rows[-1], flush=True)
    return pd.DataFrame(rows)


def pcase(h_over_eps, dlam):
    lams = list(np.round(np.arange(1.01, 1.0301, dlam), 6))
    return {"geometry": {"crack": "cross", "a": 0.1, "D": 10.0, "H": 1.0}, "material": {"nu": 0.4995},
            "fracture": {"Gc": GC, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": h_over_eps},
            "stretches": {"values": [1.005, *lams]}, "stop": {"arm_growth": 0.02},
            "solver": {"time_limit": 900}, "output": {"fields": False, "picture": False}}


def phasefield_part(tmp):
    results = {}
    for r in (1 / 3, 1 / 4, 1 / 5):
        for d in (0.002, 0.001, 0.0005):
            t0 = time.perf_counter()
            side = run_phasefield(pcase(r, d), Path(tmp) / "pf", progress=None)
            wall = time.perf_counter() - t0
            h = pd.read_csv(Path(tmp) / "pf" / "history.csv")
            first = side["first_growth"]
            results[(r, d)] = {"h_over_eps": r, "dlam": d, "status": side["status"], "wall_time": wall,
                               "lambda_init": first["stretch"] if first else np.nan,
                               "force_1014": float(np.interp(1.014, h.stretch, h.force)),
                               "passes": int(h.passes.sum())}
            print(results[(r, d)], flush=True)
    ref = results[(1 / 5, 0.0005)]
    rows = []
    for v in results.values():
        rows.append({**v, "err_lambda_init": abs(v["lambda_init"] - ref["lambda_init"]) / (ref["lambda_init"] - 1),
                     "err_force": abs(v["force_1014"] / ref["force_1014"] - 1),
                     "reference": v is ref})
    return pd.DataFrame(rows)


def frontier(df, err):
    """Rows on the error–time frontier: no other row is both faster and more accurate."""
    d = df[np.isfinite(df[err]) & ~df.reference].sort_values("wall_time")
    best, keep = np.inf, []
    for i, r in d.iterrows():
        if r[err] < best:
            keep.append(i)
            best = r[err]
    return df.loc[keep]


def plot(jdf, pdf, png):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [(jdf, "err_G", "J-curve: max rel. error of $G^H, G^V$", {"quick": dict(h_tip=0.0025, num=40, tol=1e-10),
                                                                         "paper": dict(h_tip=0.00125, num=80, tol=1e-10)}),
              (jdf, "err_lambda_c", "J-curve: rel. error of $λ_c − 1$ ($G_c$ = 0.1 N/mm)", {}),
              (pdf, "err_lambda_init", "phase field: rel. error of $λ_{init} − 1$ (0: plotted at the floor)", {}),
              (pdf, "err_force", "phase field: rel. error of the force at λ = 1.014", {})]
    panels = [p for p in panels if p[0] is not None]
    fig, axes = plt.subplots(1, len(panels), figsize=(4.5 * len(panels), 4), layout="constrained")
    for ax, (df, err, title, marks) in zip(np.atleast_1d(axes), panels):
        d = df[~df.reference]
        floor = max(d[err][d[err] > 0].min() / 3, 1e-7) if (d[err] > 0).any() else 1e-7
        ax.loglog(d.wall_time, d[err].clip(lower=floor), "o", color="0.6", ms=4, label="runs")
        f = frontier(df, err)
        ax.loglog(f.wall_time, f[err].clip(lower=floor), "-", color="C0", label="frontier")
        for name, sel in marks.items():
            m = d[np.logical_and.reduce([np.isclose(d[k], v) for k, v in sel.items()])]
            ax.loglog(m.wall_time, m[err].clip(lower=floor), "*", ms=12, label=name)
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("relative error")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    fig.savefig(png, dpi=130)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", choices=("jcurve", "phasefield", "all", "plot"), default="all",
                    help="plot: only redraw the figure from the CSVs")
    args = ap.parse_args(argv)
    OUT.mkdir(parents=True, exist_ok=True)
    jdf = pdf = None
    with tempfile.TemporaryDirectory() as tmp:
        if args.part in ("jcurve", "all"):
            jdf = jcurve_part(tmp)
            jdf.to_csv(OUT / "error_vs_time_jcurve.csv", index=False)
        elif (OUT / "error_vs_time_jcurve.csv").exists():
            jdf = pd.read_csv(OUT / "error_vs_time_jcurve.csv")
        if args.part in ("phasefield", "all"):
            pdf = phasefield_part(tmp)
            pdf.to_csv(OUT / "error_vs_time_phasefield.csv", index=False)
        elif (OUT / "error_vs_time_phasefield.csv").exists():
            pdf = pd.read_csv(OUT / "error_vs_time_phasefield.csv")
    plot(jdf, pdf, OUT / "error_vs_time.png")
    print("wrote", OUT / "error_vs_time.png")


if __name__ == "__main__":
    from solver.fem.compat import quiet_jit_logging

    quiet_jit_logging()  # no gcc command lines from the form compiler
    main()
