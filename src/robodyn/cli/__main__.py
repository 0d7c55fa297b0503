"""`python -m robodyn.cli ...` runs the `robodyn` command."""
import sys

from . import main

if __name__ == "__main__":
    sys.exit(main())
