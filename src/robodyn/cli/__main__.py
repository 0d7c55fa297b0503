"""`python -m robodyn.cli ...` runs the `robodyn` command."""
import sys

from . import main

sys.exit(main())
