"""``python -m pathbench.tune`` runs ``pathbench-tune``."""

from pathbench.tune.cli import main

if __name__ == "__main__":
    main()
