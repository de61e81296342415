# @package hydra.launcher
# Jobs on a SLURM cluster through hydra-submitit-launcher (pip install "pathbench[slurm]").
#   pathbench -m hydra/launcher=slurm hydra.launcher.partition=NAME planner=all env=env1,env2
# Each job then runs its trials on the node's cores (runner.n_jobs=auto).
# Not tested here: this machine has no SLURM; tests only check that the config composes.
defaults:
  - submitit_slurm
timeout_min: 240
nodes: 1
tasks_per_node: 1
cpus_per_task: 8
mem_gb: 16
partition: null
array_parallelism: 64
