"""The typed schema of pathbench's settings: every config key checked before the first trial.

One module per block: ``runner`` (conf/runner), ``env`` (conf/env), ``planner``
(conf/planner), ``job`` (the whole config: these plus ``seed`` and ``smooth``), ``memory``
(the estimate and its bound, ``runner.memory_limit_mb``), ``names`` (names that become file
paths) and ``compose`` (every job of a command line, composed as Hydra will, checked before
Hydra starts). A bad value raises :class:`pathbench.errors.ConfigError` with a one-line
message: the key, the value, what is allowed.
"""

from pathbench.settings.job import JobSettings, check_job
from pathbench.settings.names import safe_name

__all__ = ["JobSettings", "check_job", "safe_name"]
