import json


def figure_runs(fig):
    """[(panel index, kind, study, case path)] of every run a figure draws."""
    out = []
    for i, panel in enumerate(FIGURES[fig]["panels"]):
        for kind in ("jcurves", "phasefield"):
            names = panel.get(kind) or []
            for name in [names] if isinstance(names, str) else names:
                out += [(i, kind, name, p) for p, _ in RUNS[kind][name]]
    return sorted(out)   # canonical order: a reordered config is the same figure


def run_file(kind, path):
    return (f"results/runs/jcurve/{path}/jcurve.csv" if kind == "jcurves"
            else f"results/runs/phasefield/{path}/history.csv")


rule figure:
    input: lambda w: sorted({run_file(k, p) for _, k, _, p in figure_runs(w.fig)})
    output:
        png=report("results/figures/{fig}.png", caption="../report/figure.rst", category="Figures"),
        pdf="results/figures/{fig}.pdf",
        csv="results/figures/{fig}.csv",
    params:
        # canonical JSON: the same figure written with its keys in another order is unchanged
        spec=lambda w: json.dumps(FIGURES[w.fig], sort_keys=True),
        runs=lambda w: [(i, k, p, run_file(k, p)) for i, k, _, p in figure_runs(w.fig)],
    log: "results/logs/figures/{fig}.log"
    script: "../scripts/figure.py"


# one target per figure: `snakemake -j2 fig3` builds only what Fig. 3 needs
for _fig in FIGURES:
    rule:
        name: _fig
        input: expand("results/figures/{fig}.{ext}", fig=_fig, ext=("png", "pdf", "csv"))
