"""The phase-field panels: z contours of each run, force–stretch, and the phase-field outcome
against the J-curve prediction."""

import numpy as np
import pandas as pd

from ..layer.critical import critical_stretch
from ..layer.geometry import LayerGeometry
from .common import ARM_NAMES, curves, fixed, flat, labels, status_note
from .zfield import draw_z, shown_nodes


MAX_WINDOW_ASPECT = 2.5     # a cut-out wider than this (width/height) has its y axis stretched


def _window(run, deformed=False):
    """Cut-out (x0, x1, y0, y1) in mm near the cracks (of the deformed configuration if
    `deformed`). Without pre-crack: the whole thickness, and along x twice the reach of the
    damage (z < 0.5; the whole model while there is none); with a crack nucleated away from
    the pre-crack: the whole thickness out to 1.15 times the damage's reach."""
    X, z = shown_nodes(run.snapshot, deformed)
    g = run.case["geometry"]
    x0, x1, y0, y1 = X[:, 0].min(), X[:, 0].max(), X[:, 1].min(), X[:, 1].max()
    if g["crack"] == "none":
        if (z < 0.5).any():
            x1 = min(x1, x0 + max(2.0 * (X[z < 0.5, 0].max() - x0), y1 - y0))
        return x0, x1, y0, y1
    if run.sidecar.get("nucleated_elsewhere") and (z < 0.5).any():
        # a crack nucleated away from the pre-crack: the strip from the centre out past it
        return x0, min(x1, x0 + 1.15 * (X[z < 0.5, 0].max() - x0)), y0, y1
    h = run.table
    grown = max(h.growth_H.max(), h.growth_V.max()) if len(h) else 0.0
    r = min(max(3.0 * (g["a"] + grown), 0.25), x1 - x0, y1 - y0)
    yc = LayerGeometry(**{k: g[k] for k in ("D", "H", "crack", "a", "d")}).yc    # the crossing point
    yb = max(y0, yc - r / 2) if y0 < yc else y0
    return x0, x0 + r, yb, min(y1, yb + r)


def panel_contours(sf, spec, studies):
    """Phase-field z of each run at its last stretch, cut out near the cracks (reference
    configuration, or deformed with `deformed: true`), titled with the run and its outcome."""
    runs = studies["phasefield"]
    deformed = spec.get("deformed", False)
    axes = np.atleast_1d(sf.subplots(1, len(runs)))
    rows, m = [], None
    for ax, run, label in zip(axes, runs, labels(runs)):
        side = run.sidecar
        first = side.get("first_growth")
        outcome = (f"{ARM_NAMES[first['arm']]} arm grows first at λ = {first['stretch']:.3f}"
                   if first else "no growth")
        away = side.get("nucleated_elsewhere")
        if away:
            outcome = (f"{outcome if first else 'no arm grows'}\na crack nucleates at x = {fixed(away['x'])} mm,"
                       f" λ = {away['stretch']:.3f}")
        if run.case["geometry"]["crack"] == "none" and len(run.table):
            last = run.table.iloc[-1]     # nucleation: where z is smallest
            outcome = f"min z = {last.min_z:.2f} at (x, y) = ({fixed(last.min_z_x)}, {fixed(last.min_z_y)}) mm"
            if last.growth_H > 0 or last.growth_V > 0:    # extents = size of the broken zone
                outcome += f"\nbroken zone {last.growth_H:.2g} × {last.growth_V:.2g} mm (x × y)"
        if run.snapshot is None:
            ax.text(0.5, 0.5, "no snapshot\n(run failed before writing, or MPI run)",
                    ha="center", va="center", transform=ax.transAxes, fontsize=7)
            ax.set_axis_off()
        else:
            m = draw_z(ax, run.snapshot, deformed)
            x0, x1, y0, y1 = _window(run, deformed)
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("y (mm)")
            stretch = (x1 - x0) / (y1 - y0) / MAX_WINDOW_ASPECT
            if stretch > 1:     # a thin strip (the half disc): y drawn stretched, and says so
                ax.set_aspect(stretch)
                ax.set_ylabel(f"y (mm; drawn ×{stretch:.2g})")
        where = "deformed" if deformed else "reference"
        ax.set_title(f"{label}{status_note(run)}\n{outcome}\n{where}, last λ = {side.get('last_stretch', 1.0):.3f}",
                     fontsize=7)
        rows.append({"case": label, "status": run.status, "last_stretch": side.get("last_stretch"),
                     "first_growth_arm": first["arm"] if first else "none",
                     "first_growth_stretch": first["stretch"] if first else np.nan,
                     "reason": side.get("reason")})
    if m is not None:
        sf.colorbar(m, ax=list(axes), label="z (1 intact, 0 broken)", location="bottom", shrink=0.6,
                    aspect=30)
    return pd.DataFrame(rows)


def panel_force(sf, spec, studies):
    """Force on the layer against λ of each phase-field run (N/mm, or N for a disc)."""
    runs = studies["phasefield"]
    ax = sf.subplots()

    def draw(ax, df, label, color, run):
        ax.plot(df.stretch, df.force, "-", color=color, label=label + status_note(run))
        if len(df):        # the peak force
            i = int(df.force.idxmax())
            ax.plot(df.stretch[i], df.force[i], "o", color=color, ms=4)
        return df[["stretch", "force", "growth_H", "growth_V"]]

    table = curves(ax, runs, draw)
    unit = runs[0].sidecar.get("force_unit", "N/mm") if runs else "N/mm"
    ax.set_xlabel("stretch λ")
    ax.set_ylabel(f"force ({unit}{', per unit depth' if unit == 'N/mm' else ''})")
    ax.legend(fontsize=7)
    return table


_MATCH = ("geometry.crack", "geometry.D", "geometry.H", "geometry.a", "geometry.d",
          "material.law", "material.mu", "material.nu", "material.alpha")


def panel_prediction(sf, spec, studies):
    """Phase-field outcome against the J-curve prediction: for each phase-field run, the
    J-curve of the same layer and material predicts the initiating arm and λ_c (the larger of
    G^H, G^V reaches G_c). Filled: the arms agree; open: they do not."""
    jruns, pruns = studies["jcurves"], studies["phasefield"]
    ax = sf.subplots()
    rows = []
    for run, label in zip(pruns, labels(pruns)):
        f = flat(run.case)
        match = [j for j in jruns if all(str(flat(j.case).get(k)) == str(f.get(k)) for k in _MATCH)]
        first = run.sidecar.get("first_growth")
        away = run.sidecar.get("nucleated_elsewhere")
        row = {"case": label, "status": run.status,
               "pf_arm": first["arm"] if first else "none",
               "pf_stretch": first["stretch"] if first else np.nan,
               "pf_nucleated_x": away["x"] if away else np.nan,
               "pf_nucleated_stretch": away["stretch"] if away else np.nan,
               "predicted_arm": "no J-curve", "lambda_c": np.nan}
        if match:
            lc, arm, ratio = critical_stretch(match[0].table, run.case["fracture"]["Gc"])
            row.update(predicted_arm=arm, lambda_c=lc, G_ratio_at_lambda_c=ratio)
        rows.append(row)
        if np.isfinite(row["lambda_c"]) and np.isfinite(row["pf_stretch"]):
            agree = row["pf_arm"] == row["predicted_arm"]
            ax.plot(row["lambda_c"], row["pf_stretch"], "o" if agree else "s", ms=8,
                    mfc="C0" if agree else "none", mec="C0" if agree else "C3")
            ax.annotate(f" {label}: {row['pf_arm']} (pred. {row['predicted_arm']})",
                        (row["lambda_c"], row["pf_stretch"]), fontsize=6)
    df = pd.DataFrame(rows)
    good = df[np.isfinite(df.lambda_c) & np.isfinite(df.pf_stretch)] if len(df) else df
    if len(good):
        lo = min(good.lambda_c.min(), good.pf_stretch.min())
        hi = max(good.lambda_c.max(), good.pf_stretch.max())
        pad = 0.05 * (hi - lo) + 1e-3
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k:", lw=0.8)
    ax.set_xlabel("predicted λ_c (J-curve: max G = $G_c$)")
    ax.set_ylabel("phase field: λ at first growth")
    ax.set_title("filled: phase field grows the predicted arm", fontsize=8)
    missing = df[~np.isfinite(df.pf_stretch)] if len(df) else df
    if len(missing):
        ax.text(0.02, 0.98, "no growth: " + "; ".join(missing.case), transform=ax.transAxes,
                fontsize=6, va="top")
    return df
