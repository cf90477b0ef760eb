# Workflow defaults (Snakemake uses profiles/default/ automatically; `--workflow-profile none`
# turns it off). An interrupted run continues where it stopped: outputs of jobs that were
# killed are rerun (phase-field jobs resume from their checkpoints), and one job that crashes
# does not stop the others (a failed *solve* is a result, not a crash).
rerun-incomplete: true
keep-going: true
