# Snakemake 7 profile for Slurm: every point of workflows/map.smk is one batch job (sbatch), its
# state polled with scontrol (status.sh; no accounting database needed), cancelled with scancel
# when Snakemake is interrupted. The job's CPUs, memory and time limit are the rule's threads,
# mem_mb and runtime (minutes). docs/workflows.md explains the choice of a profile over --slurm.
#   snakemake -s workflows/map.smk --profile workflows/profiles/slurm --config case=... axes=... out=...
# Site options (partition, account, QOS): add them to `cluster` or set SBATCH_PARTITION,
# SBATCH_ACCOUNT, SBATCH_QOS in the environment (sbatch reads them).
cluster: >-
  sbatch --parsable --job-name=taifun-{rule}-{jobid}
  --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime}
  --output={params.slurm_log:q} --open-mode=append
cluster-status: status.sh
cluster-cancel: scancel
cluster-cancel-nargs: 100
jobs: 200
max-jobs-per-second: 10
max-status-checks-per-second: 5
# The point files are on a shared file system; allow for its delay in showing a job's file.
latency-wait: 30
# One failed point does not stop the others; the gather then names what is missing.
keep-going: true
printshellcmds: false
