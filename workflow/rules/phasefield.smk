# A phase-field run may use MPI: resources.ranks (config: resources.phasefield_ranks) ranks
# under mpirun, counted as that many cores by the scheduler. A run killed mid-way resumes
# from its checkpoint (beside the result directory) when the job is started again.
rule phasefield:
    input: mesh=lambda w: f"results/meshes/{S.phasefield_mesh_path(PHASEFIELD[w.case])}.msh"
    output:
        table="results/runs/phasefield/{case}/history.csv",
        sidecar="results/runs/phasefield/{case}/phasefield.json",
    params:
        case=lambda w: PHASEFIELD[w.case],
        mpirun=config["resources"]["mpirun"],
    log: "results/logs/phasefield/{case}.log"
    benchmark: "results/benchmarks/phasefield/{case}.tsv"
    threads: config["resources"]["phasefield_ranks"]
    resources:
        ranks=config["resources"]["phasefield_ranks"],
        tasks=config["resources"]["phasefield_ranks"],   # Slurm: --ntasks
        runtime=config["resources"]["phasefield_minutes"],
    script: "../scripts/phasefield.py"
