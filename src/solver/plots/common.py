"""What every panel uses: the runs it draws (`Run`, `load_run`), their labels (the parameters
that differ between them), colours, status notes and plain log-axis ticks."""

from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import FuncFormatter, MaxNLocator, NullFormatter  # noqa: E402

from ..physics.materials import LAW_PARAMETERS  # noqa: E402

LABELS = {"material.nu": "ν", "geometry.D": "D", "geometry.H": "H", "geometry.a": "a",
          "geometry.crack": "crack", "material.law": "law",
          **{f"material.{p}": {"alpha": "α"}.get(p, p) for p in LAW_PARAMETERS},
          "formulation": "form", "geometry.d": "d", "geometry.h_tip": "h_tip",
          "fracture.Gc": "$G_c$", "kinematics": "", "material.mu": "μ"}
ARM_NAMES = {"H": "horizontal", "V": "vertical", "both": "both", "none": "none"}


@dataclass
class Run:
    path: str
    case: dict
    sidecar: dict
    table: pd.DataFrame
    snapshot: dict | None = None

    @property
    def status(self):
        return self.sidecar.get("status", "failed")


def load_run(path, table):
    """The Run of a result directory, given its table (jcurve.csv or history.csv)."""
    import json
    from pathlib import Path

    table = Path(table)
    side_name = "jcurve.json" if table.name == "jcurve.csv" else "phasefield.json"
    side = json.loads((table.parent / side_name).read_text())
    snap = None
    if (table.parent / "snapshot.npz").exists():
        with np.load(table.parent / "snapshot.npz") as f:
            snap = {k: f[k] for k in f.files}
    return Run(path, side["parameters"], side, pd.read_csv(table), snap)


def flat(cfg, prefix=""):
    out = {}
    for k, v in cfg.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flat(v, key + "."))
        elif not isinstance(v, list):
            out[key] = v
    return out


def labels(runs):
    """Label each run by the parameters that differ between the runs (D and H as D/H)."""
    flats = [flat(r.case) for r in runs]
    for f in flats:
        if "geometry.D" in f and "geometry.H" in f:
            f["D/H"] = f"{f['geometry.D'] / f['geometry.H']:g}"
    keys = ["D/H", *(k for k in LABELS if k not in ("geometry.D", "geometry.H"))]
    varying = [k for k in keys if len({str(f.get(k)) for f in flats}) > 1]
    if not varying:   # a single run (or identical ones): say what it is rather than "case"
        varying = [k for k in ("material.nu", "D/H") if any(k in f for f in flats)]
    name = {**LABELS, "D/H": "D/H"}
    return [", ".join(f"{name[k]} = {f[k]}" if name[k] else str(f[k])
                      for k in varying if f.get(k) is not None) or "case" for f in flats]


def status_note(run):
    if run.status == "ok":
        return ""
    last = run.table.stretch.iloc[-1] if len(run.table) else 1.0
    return f" ({run.status} at λ = {last:.3f})"


def colors(n):
    return plt.cm.viridis_r([0.15 + 0.7 * i / max(1, n - 1) for i in range(n)])


def curves(ax, runs, draw):
    """draw(ax, df, label, color) for each run with its label and colour; returns the
    concatenated tables draw returns, tagged with the case and status."""
    tables = [draw(ax, run.table, label, color, run).assign(case=label, status=run.status)
              for run, label, color in zip(runs, labels(runs), colors(len(runs)))]
    return pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()


def fixed(value, digits=2):
    """`value` to `digits` decimals, with no sign on a value that rounds to zero (a coordinate
    on a symmetry line is often −1e-19 mm, which plain formatting prints as "-0.00")."""
    return f"{round(float(value), digits) + 0.0:.{digits}f}"


def plain_log_ticks(ax):
    """Tick labels of a log y axis as plain numbers (0.95, 1.2, not 9.5×10⁻¹); the minor ticks
    are labelled too when the axis spans less than a decade."""
    lo, hi = ax.get_ylim()
    fmt = FuncFormatter(lambda v, _: f"{v:.3g}")
    ax.yaxis.set_major_formatter(fmt)
    ax.yaxis.set_minor_formatter(NullFormatter())
    if 0 < lo and hi / lo < 10.0:
        # less than a decade: a log axis has few or no ticks there (none between 1 and 2);
        # put evenly spaced plain ones, keeping the limits
        ticks = [t for t in MaxNLocator(6, steps=[1, 2, 2.5, 5, 10]).tick_values(lo, hi) if lo <= t <= hi]
        ax.set_yticks(ticks)
        ax.set_ylim(lo, hi)


def aspect(case):
    return case["geometry"]["D"] / case["geometry"]["H"]


# ------------------------------------------------------------------ J-curve panels
