# Snakemake profile for a Slurm cluster (Snakemake 9 + snakemake-executor-plugin-slurm, which
# scripts/setup.sh installs). The same study runs unchanged:
#   .venv/bin/snakemake --profile profiles/slurm [--configfile my-study.yaml]
# Each job is one sbatch submission; a phase-field job asks for resources.phasefield_ranks
# tasks (config.yaml) and runs them under the config's MPI launcher (set resources.mpirun to
# "srun" on clusters that want it). Adapt partition/account to your site (or pass
# --default-resources slurm_partition=... slurm_account=...).
executor: slurm
jobs: 50                      # at most this many jobs queued or running at once
latency-wait: 60              # shared file systems can be slow to show outputs
retries: 1                    # a job killed by the node resumes from its checkpoint
keep-going: true
printshellcmds: true
default-resources:
  slurm_partition: "compute"
  runtime: 30                 # minutes
  mem_mb_per_cpu: 2000
  cpus_per_task: 1
set-resources:
  phasefield:
    runtime: 120
    mem_mb_per_cpu: 3000
set-threads:
  jcurve: 1
