"""``python -m pathbench`` is the ``pathbench`` command."""

from pathbench.cli import main

main()
