# Confined-layer fracture pipeline. `snakemake -j2` builds every figure of config.yaml;
# `snakemake -j2 --configfile my-study.yaml` runs a user study. See README.md.
import os

from snakemake.utils import validate

from solver import study as S

configfile: os.path.join(workflow.basedir, "config.yaml")
validate(config, "workflow/schemas/config.schema.yaml")

FIDELITY = config["fidelities"][config["fidelity"]]
CASES, STUDY_CASES = {}, {}
for _name, _study in config["jcurves"].items():
    _cases = S.expand(_study, FIDELITY, _name)   # validates every case: bad input stops here
    STUDY_CASES[_name] = [S.case_path(c) for c in _cases]
    CASES.update({S.case_path(c): c for c in _cases})
MESHES = {S.mesh_path(c): c for c in CASES.values()}

wildcard_constraints:
    case=r"[^ ]+",
    mesh=r"[^/]+",

include: "workflow/rules/jcurve.smk"
include: "workflow/rules/figures.smk"


rule all:
    input:
        expand("results/figures/{study}_jcurves.png", study=STUDY_CASES),
