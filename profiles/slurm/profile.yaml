# Slurm profile: `snakemake --workflow-profile profiles/slurm` (needs
# snakemake-executor-plugin-slurm, pinned in requirements.lock; README, "Running on
# a Slurm cluster"). Every rule declares threads, mem_mb and runtime (minutes), so
# no rule needs editing; set your account and partition here (or with
# --default-resources slurm_account=... slurm_partition=... on the command line).
# tests/slurm/run.sh runs the workflow with this file unchanged.
executor: slurm
jobs: 50
latency-wait: 60
rerun-incomplete: true
printshellcmds: true
retries: 1
default-resources:
  slurm_account: "your_account"
  slurm_partition: "your_partition"
  mem_mb: 2000
  runtime: 15
  # no cpus_per_task: the plugin asks --cpus-per-task=<threads> of each rule (a
  # default here would override a rule's threads)
# The whole workflow is a few CPU minutes: group the per-set jobs so that each
# cluster job runs one set's chain (linearise, modes, screw) instead of paying the
# queue for each step; parameterise, not connected to the chain, is a group job
# of its own (one connected component per group job).
groups:
  parameterise: per_set
  linearise: per_set
  modes: per_set
  screw: per_set
group-components:
  per_set: 1
