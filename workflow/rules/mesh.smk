rule mesh:
    output:
        mesh="results/meshes/{mesh}.msh",
        sha="results/meshes/{mesh}.msh.sha256",
    params:
        case=lambda w: MESHES[w.mesh] if w.mesh in MESHES else PF_MESHES[w.mesh],
        kind=lambda w: "jcurve" if w.mesh in MESHES else "phasefield",
    log: "results/logs/mesh/{mesh}.log"
    script: "../scripts/mesh.py"
