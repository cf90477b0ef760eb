"""Figures in the style of the paper's panels, each with the table behind it."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

LABELS = {"material.nu": "ν", "geometry.D": "D", "geometry.H": "H", "geometry.a": "a",
          "geometry.crack": "crack", "material.law": "law", "material.alpha": "α",
          "formulation": "form", "geometry.d": "d", "geometry.h_tip": "h_tip"}


def _flat(cfg, prefix=""):
    out = {}
    for k, v in cfg.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(_flat(v, key + "."))
        elif not isinstance(v, list):
            out[key] = v
    return out


def _labels(sidecars):
    """Label each run by the parameters that differ between the runs."""
    flats = [_flat(s["parameters"]) for s in sidecars]
    varying = [k for k in LABELS if len({str(f.get(k)) for f in flats}) > 1]
    return [", ".join(f"{LABELS[k]} = {f[k]}" for k in varying) or "case" for f in flats]


def jcurve_figure(runs, png, pdf, csv):
    """runs: [(jcurve.csv path, sidecar dict)]. Left: G^H (solid), G^V (dashed) vs λ; right:
    G^H/G^V vs λ with the line G^H/G^V = 1. A failed run is drawn up to its last converged λ
    and marked ×, with the stretch in the legend."""
    sides = [s for _, s in runs]
    labels = _labels(sides)
    fig, (ax_g, ax_r) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    tables = []
    for (path, side), label, color in zip(runs, labels, plt.cm.viridis_r([0.15 + 0.7 * i / max(1, len(runs) - 1) for i in range(len(runs))])):
        df = pd.read_csv(path)
        if side["status"] != "ok":
            label += f" (stopped at λ = {side['failure']['last_stretch']:.3f})"
        if side.get("faces_overlap"):
            label += " (crack faces overlap)"
        ax_g.plot(df.stretch, df.G_H, "-", color=color, label=f"$G^H$, {label}")
        ax_g.plot(df.stretch, df.G_V, "--", color=color, label=f"$G^V$, {label}")
        ax_r.plot(df.stretch, df.G_H / df.G_V, "-", color=color, label=label)
        if side["status"] != "ok" and len(df):
            ax_r.plot(df.stretch.iloc[-1], (df.G_H / df.G_V).iloc[-1], "x", color=color, ms=8)
        tables.append(df.assign(case=label, status=side["status"]))
    ax_g.set_xlabel("stretch λ")
    ax_g.set_ylabel("energy release rate G (N/mm)")
    ax_g.set_yscale("log")
    ax_g.legend(fontsize=7)
    ax_r.axhline(1.0, color="k", lw=0.8, ls=":")
    ax_r.set_xlabel("stretch λ")
    ax_r.set_ylabel("$G^H/G^V$")
    ax_r.set_yscale("log")
    ax_r.legend(fontsize=8)
    ax_r.set_title("$G^H/G^V < 1$: the vertical (load-parallel) arm is favoured", fontsize=9)
    fig.savefig(png, dpi=150)
    fig.savefig(pdf)
    plt.close(fig)
    pd.concat(tables, ignore_index=True).to_csv(csv, index=False)
