# Trials on a dask cluster (one client per process, trials sent in batches). Set the scheduler address:
#   pathbench runner=dask runner.scheduler=tcp://HOST:8786 ...
# Time limits are enforced inside Python code only (no supervision of remote workers: a
# crash or a native hang is dask's to handle; docs/reliability.md).
defaults:
  - local
  - _self_
backend: dask
scheduler: ???
