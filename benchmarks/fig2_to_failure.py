"""Fig. 2(c, d) past the workflow's stop: the horizontal-only and the vertical-only initial
crack (a = 0.1 mm, D/H = 10, ν = 0.4995, G_c = 0.1 N/mm, σ_ts = 1, σ_hs = 2 MPa, ε = 0.02 mm,
h = ε/3, bulk term degraded in tension only) loaded to λ = 1.1 in 40 steps with no arm-growth
stop, up to 4 000 staggered passes per step. The horizontal crack's mesh is refined along the
whole mid-plane, along which it runs; the vertical crack's along its growth paths, and the run
refines where its crack goes (on the mesh refined along the whole mid-plane its u solve fails
at λ = 1.0426). Each run is `solver phasefield` on the case below; under load control they take hours on this
machine because a crack that runs at fixed λ is followed about one element per three passes.
With `--damage-control MM` a load step that needs more than 30 passes is undone and the run
goes on in path steps of that damage (solver.damage_control), in which λ may fall.

Writes benchmarks/results/fig2_to_failure.csv (both histories: stretch, force, dissipated and
elastic energy, arm growths, passes, with the run's status and reason in every row) and
fig2_to_failure.png (force and dissipated energy against λ); with `--refine-below` also the
phase field of each run's latest state (…_z_<crack>.png).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/fig2_to_failure.py --out DIR   # runs both, in parallel
    .venv/bin/python benchmarks/fig2_to_failure.py --out DIR --collect                  # only tabulate DIR
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/fig2_to_failure.py --out DIR --damage-control 0.05
    OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/fig2_to_failure.py --out DIR --damage-control 0.05 --refine-below 0.5

With `--only horizontal` (or vertical) only that crack is run or tabulated; the other crack's
rows of the CSV are kept as they are.
"""

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]
CRACKS = ("horizontal", "vertical")


REFINE = {"horizontal": [[0.0, 0.0, 5.0, 0.0]], "vertical": None}


def case(crack, damage_control=None, refine_below=None):
    solver = {"time_limit": None, "max_passes": 4000, "max_total_passes": 40000}
    if damage_control:
        solver.update(damage_control=damage_control, max_passes=400, max_path_steps=1000)
    refine = REFINE[crack]
    if refine_below:        # the run refines wherever damage goes: growth paths only to start
        solver.update(refine_below=refine_below, refine_passes=5)
        refine = None
    return {"geometry": {"D": 10.0, "H": 1.0, "crack": crack, "a": 0.1, "refine": refine},
            "material": {"law": "neo-hookean", "mu": 1.0, "nu": 0.4995},
            "fracture": {"Gc": 0.1, "sigma_ts": 1.0, "sigma_hs": 2.0, "eps": 0.02, "h_over_eps": 0.33,
                         "volumetric": "tension"},
            "stretches": {"stop": 1.1, "num": 40},
            "solver": solver,
            "output": {"fields": False, "picture": True}}


def run(out, cracks, damage_control=None, refine_below=None):
    out.mkdir(parents=True, exist_ok=True)
    procs = []
    for crack in cracks:
        cfg = out / f"{crack}.yaml"
        cfg.write_text(yaml.safe_dump(case(crack, damage_control, refine_below)))
        env = {**os.environ, "OPENBLAS_NUM_THREADS": "1"}
        with open(out / f"{crack}.log", "w") as log:
            procs.append(subprocess.Popen([sys.executable, "-m", "solver", "phasefield", "--config", str(cfg),
                                           "--out", str(out / f"out-{crack}")], stdout=log, stderr=log, env=env))
    for p in procs:
        p.wait()


def collect(out, cracks):
    """The histories of the runs of `cracks` (the checkpoint's rows while a run is still going)."""
    frames = []
    for crack in cracks:
        done = out / f"out-{crack}"
        if (done / "history.csv").exists():
            hist = pd.read_csv(done / "history.csv")
            side = json.loads((done / "phasefield.json").read_text())
            status, reason = side["status"], side["reason"]
        else:
            steps = sorted((out / f".out-{crack}.checkpoint").glob("step-*[0-9]"))
            state = json.loads((steps[-1] / "state.json").read_text())
            hist = pd.DataFrame(state["rows"])
            status, reason = "unfinished", f"running or stopped after λ = {hist.stretch.iloc[-1]:.4f}"
        frames.append(hist.assign(crack=crack, status=status, reason=reason))
    return pd.concat(frames, ignore_index=True)


def plot(df, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for crack, g in df.groupby("crack"):
        a.plot(g.stretch, g.force, "-o", ms=3, label=f"{crack}-only ({g.status.iloc[0]})")
        b.plot(g.stretch, g.dissipated_energy, "-o", ms=3, label=f"{crack}-only")
        i = g.force.idxmax()
        a.annotate(f"{g.force[i]:.2f} N/mm", (g.stretch[i], g.force[i]), textcoords="offset points",
                   xytext=(0, 6), ha="center", fontsize=8)
    a.set(xlabel="stretch λ", ylabel="force (N/mm)", title="force (whole layer, per unit depth)")
    b.set(xlabel="stretch λ", ylabel="dissipated energy (N)", title="phase-field dissipation")
    a.margins(y=0.1)        # room for the peak labels
    for ax in (a, b):
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    fig.savefig(path, dpi=130)


def latest_z(out, crack):
    """({X (n, 2) mm, z, tri}, λ) of the run's latest state: its final fields (snapshot.npz)
    once it has ended, else the newest step of its checkpoint (the arrays of a serial run, z at
    the mesh nodes that the checkpoint's dof keys name)."""
    done = out / f"out-{crack}"
    if (done / "snapshot.npz").exists():
        return dict(np.load(done / "snapshot.npz")), pd.read_csv(done / "history.csv").stretch.iloc[-1]
    import meshio

    ckpt = out / f".out-{crack}.checkpoint"
    step = sorted(ckpt.glob("step-*[0-9]"))[-1]
    arrays, msh = np.load(step / "rank0.npz"), meshio.read(ckpt / "mesh.msh")
    z = np.ones(len(msh.points))
    z[arrays["keys_z"].astype(int)] = arrays["z"]
    lam = json.loads((step / "state.json").read_text())["rows"][-1]["stretch"]
    return {"X": msh.points[:, :2], "z": z, "tri": msh.cells_dict["triangle"]}, lam


def draw_damage(out, cracks, path):
    """z over the model (x = 0..D/2, y = 0..H/2) of each crack's latest state, one panel each."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from solver.plots.zfield import draw_z

    fig, axes = plt.subplots(len(cracks), 1, figsize=(10.5, 2.2 * len(cracks) + 0.6), constrained_layout=True,
                             squeeze=False)
    for ax, crack in zip(axes[:, 0], cracks):
        snap, lam = latest_z(out, crack)
        m = draw_z(ax, snap)
        ax.set(xlim=(0.0, 5.0), ylim=(0.0, 0.5), xlabel="x (mm)", ylabel="y (mm)",
               title=f"{crack}-only crack, λ = {lam:.4f}: phase field z (mid-plane y = 0, plate y = 0.5)")
    fig.colorbar(m, ax=axes[:, 0], label="z (1 intact, 0 broken)")
    fig.savefig(path, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True, help="folder for the two runs")
    ap.add_argument("--collect", action="store_true", help="only tabulate and draw the runs in --out")
    ap.add_argument("--only", nargs="+", choices=CRACKS, default=list(CRACKS),
                    help="run (or tabulate) only these cracks; the CSV keeps the other's rows")
    ap.add_argument("--damage-control", type=float, default=None, metavar="MM",
                    help="go on under damage control (solver.damage_control, e.g. 0.05 mm) once a "
                         "load step needs more than 30 passes; results as fig2_to_failure_damage.*")
    ap.add_argument("--refine-below", type=float, default=None, metavar="Z",
                    help="both cracks refined on their growth paths only, and wherever z falls below Z "
                         "in cells that do not resolve ε (solver.refine_below, e.g. 0.5; up to 5 "
                         "meshes); results with the suffix _refined")
    args = ap.parse_args()
    if not args.collect:
        run(args.out, args.only, args.damage_control, args.refine_below)
    keep = ["crack", "stretch", "force", "elastic_energy", "dissipated_energy", "growth_H", "growth_V",
            "passes", "status", "reason"]
    res = ROOT / "benchmarks" / "results"
    df = collect(args.out, args.only)[keep]
    name = "fig2_to_failure" + ("_damage" if args.damage_control else "") + ("_refined" if args.refine_below else "")
    path = res / f"{name}.csv"
    if path.exists():
        old = pd.read_csv(path)
        df = pd.concat([old[~old.crack.isin(args.only)], df], ignore_index=True)
    df.to_csv(path, index=False)
    plot(df, res / f"{name}.png")
    if args.refine_below:       # where the bulk damage is that the refinement follows
        draw_damage(args.out, args.only, res / f"{name}_z_{'_'.join(args.only)}.png")
    for crack, g in df.groupby("crack"):
        i = g.force.idxmax()
        print(f"{crack}: peak {g.force[i]:.3f} N/mm at λ = {g.stretch[i]:.4f}; last λ = {g.stretch.iloc[-1]:.4f}, "
              f"force {g.force.iloc[-1]:.3f}, dissipated {g.dissipated_energy.iloc[-1]:.4f} N; {g.status.iloc[0]}")


if __name__ == "__main__":
    main()
