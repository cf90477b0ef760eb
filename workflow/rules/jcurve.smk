rule mesh:
    output: "results/meshes/{mesh}.msh"
    params: case=lambda w: MESHES[w.mesh]
    log: "results/logs/mesh/{mesh}.log"
    script: "../scripts/mesh.py"


rule jcurve:
    input: mesh=lambda w: f"results/meshes/{S.mesh_path(CASES[w.case])}.msh"
    output:
        table="results/runs/jcurve/{case}/jcurve.csv",
        sidecar="results/runs/jcurve/{case}/jcurve.json",
    params: case=lambda w: CASES[w.case]
    log: "results/logs/jcurve/{case}.log"
    benchmark: "results/benchmarks/jcurve/{case}.tsv"
    threads: 1
    script: "../scripts/jcurve.py"
