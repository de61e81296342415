# Trials on a dask cluster (joblib's dask backend). Set the scheduler address:
#   pathbench runner=dask runner.scheduler=tcp://HOST:8786 ...
# Time limits are enforced inside Python code only (no watchdog on remote workers).
defaults:
  - local
  - _self_
backend: dask
scheduler: ???
