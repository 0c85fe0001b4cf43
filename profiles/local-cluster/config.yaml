# Snakemake's generic cluster executor with a stand-in batch system on this machine
# (submit.py, status.py, cancel.py beside this file; each job runs in a sandbox holding only
# its declared inputs). It tries the cluster path without a cluster:
#
#   pip install snakemake-executor-plugin-cluster-generic
#   snakemake --profile profiles/local-cluster       # from the repository root
#
# tests/test_cluster.py runs the workflow with it and compares the tables with a local run.

executor: cluster-generic
cluster-generic-submit-cmd: submit.py       # paths of files beside this profile are made absolute
cluster-generic-status-cmd: status.py
cluster-generic-cancel-cmd: cancel.py
jobs: 2                                     # jobs running at once (this machine's cores)
seconds-between-status-checks: 1
latency-wait: 10
