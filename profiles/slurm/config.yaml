# Snakemake profile for a SLURM cluster (Snakemake >= 8 with snakemake-executor-plugin-slurm).
#
#   pip install snakemake-executor-plugin-slurm
#   snakemake --profile profiles/slurm                 # from the repository root, on a login node
#   snakemake --profile profiles/slurm -n              # what would be submitted, without submitting
#
# Adapt the two placeholders below (ask your cluster's documentation or `sacctmgr show assoc
# user=$USER` for the account, `sinfo -s` for the partitions). Every other option of the
# command line can go here too (its name without the leading dashes).

executor: slurm
jobs: 100                     # at most this many jobs queued or running at once

default-resources:
  slurm_partition: "CHANGE_ME_PARTITION"   # sbatch -p
  slurm_account: "CHANGE_ME_ACCOUNT"       # sbatch -A; delete this line if your cluster has no accounts
  runtime: 60                              # wall time per job in minutes (sbatch -t)
# mem_mb is not set here: every rule declares it (estimated from the mesh's vertex count and q)
# and it becomes sbatch --mem; a rule's threads become --cpus-per-task. To change one rule:
# set-resources:
#   basis_lb:
#     mem_mb: 16000
#     runtime: 240
# set-threads:
#   geodesics: 4

# the per-pair jobs (one map and its metrics) take seconds: submit them 20 to a SLURM job
# rather than one each, so that the queue's latency is paid once per batch
groups:
  - pair=pairs
  - fmap=pairs
group-components:
  - pairs=20

latency-wait: 60              # seconds to wait for outputs to appear on a slow shared filesystem
retries: 1                    # resubmit a failed job once (e.g. a node failure)
rerun-incomplete: true        # rebuild outputs left incomplete by a killed job
keep-going: true              # one failing mesh does not stop the other jobs
printshellcmds: false
