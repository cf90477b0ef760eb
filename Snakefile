# Confined-layer fracture pipeline. `snakemake -j2` builds every figure of config.yaml;
# `snakemake -j2 --configfile my-study.yaml` runs a user study (only its own studies and
# figures; the fidelity table and resources of config.yaml are the defaults). See README.md.
import os

import yaml
from snakemake.utils import validate

from solver import study as S

with open(os.path.join(workflow.basedir, "config.yaml")) as _f:
    _DEFAULT = yaml.safe_load(_f)
if not any(k in config for k in ("jcurves", "phasefield", "figures")):
    config.update({k: v for k, v in _DEFAULT.items() if k not in config})
for _k in ("fidelity", "fidelities", "resources"):
    config.setdefault(_k, _DEFAULT[_k])
validate(config, "workflow/schemas/config.schema.yaml")

# every case of every study, resolved and validated by the solver: bad input stops here
RUNS = S.expand_config(config)
S.check_figures(config)
JCURVES = {p: c for runs in RUNS["jcurves"].values() for p, c in runs}
PHASEFIELD = {p: c for runs in RUNS["phasefield"].values() for p, c in runs}
MESHES = {S.mesh_path(c): c for c in JCURVES.values()}
PF_MESHES = {S.phasefield_mesh_path(c): c for c in PHASEFIELD.values()}
FIGURES = config.get("figures") or {}

# A corrupted or truncated mesh or result (checksum mismatch) is removed here, before the job
# graph is built, with the figures drawn from it, so that Snakemake rebuilds them (it does not
# recreate a missing intermediate whose consumers are up to date); a dry run only reports.
# A mesh is rebuilt when a job needs it.
from solver.integrity import remove_corrupt

_DRY = bool(getattr(workflow.output_settings, "dryrun", False))
_BAD = set(remove_corrupt([f"results/meshes/{m}.msh" for m in (*MESHES, *PF_MESHES)]
                          + [S.run_dir(k, p) for k in S.KINDS for runs in RUNS[k].values() for p, _ in runs],
                          dry_run=_DRY))
for _fig, _spec in FIGURES.items():
    if not _DRY and _BAD & {S.run_dir(k, p) for _, k, p in S.figure_runs(_spec, RUNS)}:
        for _ext in ("png", "pdf", "csv"):
            if os.path.exists(f"results/figures/{_fig}.{_ext}"):
                os.remove(f"results/figures/{_fig}.{_ext}")

wildcard_constraints:
    case=r"[^ ]+",
    mesh=r"[^/]+",
    fig=r"[^/.]+",

include: "workflow/rules/mesh.smk"
include: "workflow/rules/jcurve.smk"
include: "workflow/rules/phasefield.smk"
include: "workflow/rules/figures.smk"


rule all:
    input:
        expand("results/figures/{fig}.{ext}", fig=FIGURES, ext=("png", "pdf", "csv")),
